#include "sdf/sdf_scene.h"

#include <algorithm>
#include <cmath>
#include <random>

#include "core/error.h"
#include "scene/json_reader.h"
#include "sdf/sdf.h"

namespace terra {

int fractalIterations(const SdfObjectDesc& o) {
  if (o.iterations > 0) return o.iterations;
  return o.type == SdfType::Menger ? 4 : o.type == SdfType::Mandelbulb ? 8 : 12;
}

glm::dmat3 objectLocalFromWorld(const SdfObjectDesc& o) {
  const double y = glm::radians(o.rotationDeg.x), p = glm::radians(o.rotationDeg.y),
               r = glm::radians(o.rotationDeg.z);
  // worldFromLocal = Ry(yaw) * Rx(pitch) * Rz(roll); columns are the local axes.
  const glm::dmat3 ry(std::cos(y), 0, -std::sin(y), 0, 1, 0, std::sin(y), 0, std::cos(y));
  const glm::dmat3 rx(1, 0, 0, 0, std::cos(p), std::sin(p), 0, -std::sin(p), std::cos(p));
  const glm::dmat3 rz(std::cos(r), std::sin(r), 0, -std::sin(r), std::cos(r), 0, 0, 0, 1);
  return glm::transpose(ry * rx * rz);
}

double roundBoxRounding(const SdfObjectDesc& o) {
  return std::min(o.roundingMetres, 0.5 * std::min({o.size.x, o.size.y, o.size.z}));
}

glm::dvec4 shaderShapeParams(const SdfObjectDesc& o) {
  double a = o.radiusMetres, b = o.heightMetres;
  if (o.type == SdfType::Torus) b = o.tubeMetres;
  if (o.type == SdfType::RoundBox) a = roundBoxRounding(o);
  return {a, b, o.topRadiusMetres, double(fractalIterations(o))};
}

static double localDistance(const SdfObjectDesc& o, const glm::dvec3& q) {
  switch (o.type) {
    case SdfType::Sphere:
      return sdf::sdSphere(q, o.radiusMetres);
    case SdfType::Box:
      return sdf::sdBox(q, o.size * 0.5);
    case SdfType::RoundBox:
      return sdf::sdRoundBox(q, o.size * 0.5, roundBoxRounding(o));
    case SdfType::Torus:
      return sdf::sdTorus(q, {o.radiusMetres, o.tubeMetres});
    case SdfType::Capsule:
      return sdf::sdCapsule(q, 0.5 * o.heightMetres, o.radiusMetres);
    case SdfType::Cylinder:
      return sdf::sdCylinder(q, 0.5 * o.heightMetres, o.radiusMetres);
    case SdfType::Cone:
      return sdf::sdCappedCone(q, 0.5 * o.heightMetres, o.radiusMetres, o.topRadiusMetres);
    case SdfType::HexPrism:
      return sdf::sdHexPrism(q, {o.radiusMetres, 0.5 * o.heightMetres});
    case SdfType::Menger:
      return sdf::sdMenger(q, fractalIterations(o));
    case SdfType::Mandelbulb:
      return sdf::sdMandelbulb(q, fractalIterations(o));
    case SdfType::Mandelbox:
      return sdf::sdMandelbox(q, fractalIterations(o));
  }
  return 1e30;
}

// The copies whose distance is evaluated at p: the nearest cell's and, along each
// repeated axis, the neighbour on p's side. Every other copy is bounded by
// sdf::repeatFarBound (exact while no copy reaches into a neighbour's cell).
double objectDistance(const SdfObjectDesc& o, const glm::dvec3& p) {
  const glm::dmat3 localFromWorld = objectLocalFromWorld(o);
  const glm::dvec3 rel = p - o.position;
  auto copyDistance = [&](const glm::dvec3& offset) {
    return localDistance(o, localFromWorld * (rel - offset) / o.scale) * o.scale;
  };
  if (!o.repeated()) return copyDistance(glm::dvec3(0.0));
  const glm::dvec3 count(o.repeatCount), spacing = o.repeatSpacingMetres;
  const glm::dvec3 id = sdf::repeatCell(rel, spacing, count);
  const glm::dvec3 nb = sdf::repeatNeighbour(rel, spacing, count);
  double d = sdf::repeatFarBound(rel, spacing, count, id, nb, objectExtentMetres(o));
  for (int corner = 0; corner < 8; ++corner) {
    glm::dvec3 cell = id;
    for (int a = 0; a < 3; ++a)
      if (corner & (1 << a)) cell[a] = nb[a];
    if (corner != 0 && cell == id) continue;
    d = std::min(d, copyDistance(spacing * cell));
  }
  return d;
}

glm::dvec3 objectLocalHalfExtent(const SdfObjectDesc& o) {
  glm::dvec3 e(1.0);
  switch (o.type) {
    case SdfType::Sphere:
      e = glm::dvec3(o.radiusMetres);
      break;
    case SdfType::Box:
    case SdfType::RoundBox:
      e = o.size * 0.5;
      break;
    case SdfType::Torus:
      e = glm::dvec3(o.radiusMetres + o.tubeMetres, o.tubeMetres, o.radiusMetres + o.tubeMetres);
      break;
    case SdfType::Capsule:
      e = glm::dvec3(o.radiusMetres, 0.5 * o.heightMetres + o.radiusMetres, o.radiusMetres);
      break;
    case SdfType::Cylinder:
      e = glm::dvec3(o.radiusMetres, 0.5 * o.heightMetres, o.radiusMetres);
      break;
    case SdfType::Cone:
      e = glm::dvec3(std::max(o.radiusMetres, o.topRadiusMetres), 0.5 * o.heightMetres,
                     std::max(o.radiusMetres, o.topRadiusMetres));
      break;
    case SdfType::HexPrism:
      e = glm::dvec3(o.radiusMetres / std::cos(3.14159265358979 / 6.0), o.radiusMetres,
                     0.5 * o.heightMetres);
      break;
    case SdfType::Menger:
      e = glm::dvec3(1.0);
      break;
    case SdfType::Mandelbulb:
      e = glm::dvec3(1.25);
      break;
    case SdfType::Mandelbox:
      e = glm::dvec3(6.0 * 1.002);  // and the estimate's thin shell beyond it
      break;
  }
  return e;
}

glm::dvec3 objectExtentMetres(const SdfObjectDesc& o) {
  const glm::dvec3 e = objectLocalHalfExtent(o);
  // worldFromLocal is the transpose of localFromWorld; a box's extent along world axis i
  // is the sum of |worldFromLocal[i][j]| e[j].
  const glm::dmat3 m = objectLocalFromWorld(o);
  glm::dvec3 w(0.0);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) w[i] += std::abs(m[i][j]) * e[j];
  return w * o.scale;
}

double objectBoundRadius(const SdfObjectDesc& o) {
  double r = 0.0;
  switch (o.type) {
    case SdfType::Sphere:
      r = o.radiusMetres;
      break;
    case SdfType::Box:
    case SdfType::RoundBox:
      r = glm::length(o.size * 0.5);
      break;
    case SdfType::Torus:
      r = o.radiusMetres + o.tubeMetres;
      break;
    case SdfType::Capsule:
      r = 0.5 * o.heightMetres + o.radiusMetres;
      break;
    case SdfType::Cylinder:
      r = std::hypot(o.radiusMetres, 0.5 * o.heightMetres);
      break;
    case SdfType::Cone:
      r = std::hypot(std::max(o.radiusMetres, o.topRadiusMetres), 0.5 * o.heightMetres);
      break;
    case SdfType::HexPrism:
      r = std::hypot(o.radiusMetres / std::cos(3.14159265358979 / 6.0), 0.5 * o.heightMetres);
      break;
    case SdfType::Menger:
      r = std::sqrt(3.0);
      break;
    case SdfType::Mandelbulb:
      r = 1.25;
      break;
    case SdfType::Mandelbox:
      r = 6.0 * 1.002 * std::sqrt(3.0);  // scale 2: the set fills [-6, 6]^3, 2 (s + 1) / (s - 1)
      break;
  }
  // The farthest copy's centre, then the copy's own sphere.
  const double spread =
      glm::length(o.repeatSpacingMetres * (glm::dvec3(o.repeatCount) - 1.0) * 0.5);
  // Smooth blends can grow a shape by up to a quarter of the blend radius.
  return (r * o.scale + spread) * 1.0001 + 0.25 * o.blendMetres + 1e-6;
}

std::vector<SdfGroup> sdfGroups(const std::vector<SdfObjectDesc>& objects) {
  std::vector<SdfGroup> groups;
  double maxBlend = 0.0;
  for (size_t i = 0; i < objects.size(); ++i) {
    const SdfObjectDesc& o = objects[i];
    const double r = objectBoundRadius(o);
    // One copy's box, widened by the spread of the copies (and a hair for rounding).
    const glm::dvec3 half = objectExtentMetres(o) +
                            o.repeatSpacingMetres * (glm::dvec3(o.repeatCount) - 1.0) * 0.5 + 1e-6 +
                            1e-4 * r;
    if (i == 0 || o.op == SdfOp::Union) {
      groups.push_back({int(i), int(i) + 1, o.position, r, o.position - half, o.position + half});
      maxBlend = 0.0;
      continue;
    }
    SdfGroup& g = groups.back();
    g.end = int(i) + 1;
    // Subtraction and intersection only remove material; a smooth union adds its
    // member and may swell the rest by a quarter of its blend radius.
    if (o.op != SdfOp::SmoothUnion) continue;
    g.boxMin = glm::min(g.boxMin, o.position - half);
    g.boxMax = glm::max(g.boxMax, o.position + half);
    const double blendGrowth = 0.25 * o.blendMetres - 0.25 * maxBlend;
    if (blendGrowth > 0.0) {
      g.radius += blendGrowth, maxBlend = o.blendMetres;
      g.boxMin -= blendGrowth, g.boxMax += blendGrowth;
    }
    // The smallest sphere holding both spheres.
    const double dist = glm::length(o.position - g.centre);
    if (dist + r <= g.radius) continue;
    if (dist + g.radius <= r) {
      g.centre = o.position, g.radius = r;
      continue;
    }
    const double radius = 0.5 * (dist + g.radius + r);
    g.centre += (o.position - g.centre) * ((radius - g.radius) / dist);
    g.radius = radius;
  }
  return groups;
}

SdfSample groupSample(const std::vector<SdfObjectDesc>& objects, const SdfGroup& g,
                      const glm::dvec3& p) {
  SdfSample acc{objectDistance(objects[size_t(g.first)], p), objects[size_t(g.first)].material};
  for (int i = g.first + 1; i < g.end; ++i) {
    const SdfObjectDesc& o = objects[size_t(i)];
    const double d = objectDistance(o, p);
    switch (o.op) {
      case SdfOp::Union:  // opens a group; never inside one
        break;
      case SdfOp::Subtract:
        acc.distance = sdf::opSubtract(acc.distance, d);
        break;
      case SdfOp::Intersect:
        acc.distance = sdf::opIntersect(acc.distance, d);
        break;
      case SdfOp::SmoothUnion:
        if (d < acc.distance) acc.material = o.material;
        acc.distance = sdf::opSmoothUnion(acc.distance, d, o.blendMetres);
        break;
      case SdfOp::SmoothSubtract:
        acc.distance = sdf::opSmoothSubtract(acc.distance, d, o.blendMetres);
        break;
      case SdfOp::SmoothIntersect:
        acc.distance = sdf::opSmoothIntersect(acc.distance, d, o.blendMetres);
        break;
    }
  }
  return acc;
}

SdfSample sceneSample(const std::vector<SdfObjectDesc>& objects,
                      const std::vector<SdfGroup>& groups, const glm::dvec3& p) {
  SdfSample best;
  for (const SdfGroup& g : groups) {
    const SdfSample s = groupSample(objects, g, p);
    if (s.distance < best.distance) best = s;
  }
  return best;
}

double sceneDistance(const std::vector<SdfObjectDesc>& objects, const glm::dvec3& p) {
  return sceneSample(objects, sdfGroups(objects), p).distance;
}

void validateObjects(const Scene& scene) {
  for (size_t i = 0; i < scene.objects.size(); ++i) {
    const SdfObjectDesc& o = scene.objects[i];
    if (!o.repeated()) continue;
    const glm::dvec3 extent = objectExtentMetres(o);
    static const char* kAxes = "xyz";
    for (int a = 0; a < 3; ++a)
      if (o.repeatCount[a] > 1 && o.repeatSpacingMetres[a] < 2.0 * extent[a])
        throw InputError(scene.keyLocation("objects[" + std::to_string(i) + "].repeat_spacing"),
                         std::string("copies would overlap: at least ") +
                             formatNumber(2.0 * extent[a]) + " m needed along " + kAxes[a] +
                             ", got " + formatNumber(o.repeatSpacingMetres[a]));
  }
}

void placeOnGround(Scene& scene, const Heightfield& hf, const TerrainFrame& frame) {
  // A group's members that are not on_ground themselves move with the group's first
  // object, so that a shape and what is carved from it stay together.
  double groupLift = 0.0;
  for (SdfObjectDesc& o : scene.objects) {
    const bool head = &o == &scene.objects.front() || o.op == SdfOp::Union;
    if (head) groupLift = 0.0;
    if (!o.onGround) {
      if (!head) o.position.y += groupLift;
      continue;
    }
    const double yBefore = o.position.y;
    // The lowest surface point: project many points of the bounding sphere onto the
    // surface (one gradient step lands exactly for an exact SDF), keep the lowest, then
    // refine it by descending along the surface.
    SdfObjectDesc local = o;
    local.position = glm::dvec3(0.0);
    local.repeatCount = glm::ivec3(1);
    const double r = objectBoundRadius(local);
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    auto grad = [&](const glm::dvec3& p) {
      const double e = 1e-5 * r;
      return glm::dvec3(objectDistance(local, p + glm::dvec3(e, 0, 0)) -
                            objectDistance(local, p - glm::dvec3(e, 0, 0)),
                        objectDistance(local, p + glm::dvec3(0, e, 0)) -
                            objectDistance(local, p - glm::dvec3(0, e, 0)),
                        objectDistance(local, p + glm::dvec3(0, 0, e)) -
                            objectDistance(local, p - glm::dvec3(0, 0, e))) /
             (2 * e);
    };
    auto project = [&](glm::dvec3 p) {
      for (int k = 0; k < 8; ++k) p -= grad(p) * objectDistance(local, p);
      return p;
    };
    glm::dvec3 best(0.0, 1e30, 0.0);
    for (int i = 0; i < 2000; ++i) {
      glm::dvec3 p =
          project(glm::dvec3(u(rng) * r, -r * (0.5 + 0.5 * std::abs(u(rng))), u(rng) * r));
      if (std::abs(objectDistance(local, p)) < 1e-6 * r && p.y < best.y) best = p;
    }
    if (best.y > 1e29) best = glm::dvec3(0.0, -r, 0.0);
    // Refine: slide downhill along the surface (the downward direction projected on the
    // tangent plane), halving the step whenever it no longer descends.
    double step = 0.05 * r;
    for (int it = 0; it < 400 && step > 1e-9 * r; ++it) {
      const glm::dvec3 n = glm::normalize(grad(best));
      glm::dvec3 down = glm::dvec3(0.0, -1.0, 0.0) + n * n.y;
      const double len = glm::length(down);
      if (len < 1e-12) break;  // the normal points straight down: the lowest point
      const glm::dvec3 candidate = project(best + down / len * step);
      if (candidate.y < best.y)
        best = candidate;
      else
        step *= 0.5;
    }
    const double lowest = best.y;
    double ground = 1e300;
    const glm::dvec3 half = (glm::dvec3(o.repeatCount) - 1.0) * 0.5;
    for (int i = 0; i < o.repeatCount.x; ++i)
      for (int k = 0; k < o.repeatCount.z; ++k)
        ground = std::min(
            ground, surfaceHeight(hf, frame, o.position.x + (i - half.x) * o.repeatSpacingMetres.x,
                                  o.position.z + (k - half.z) * o.repeatSpacingMetres.z));
    // Copies stacked along y: the lowest copy rests on the ground.
    o.position.y = ground - lowest + half.y * o.repeatSpacingMetres.y;
    if (head) groupLift = o.position.y - yBefore;
  }
  for (LightDesc& l : scene.lights)
    if (l.onGround) l.position.y += surfaceHeight(hf, frame, l.position.x, l.position.z);
}

}  // namespace terra
