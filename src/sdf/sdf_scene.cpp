#include "sdf/sdf_scene.h"

#include <algorithm>
#include <cmath>
#include <random>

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

static double localDistance(const SdfObjectDesc& o, const glm::dvec3& q) {
  switch (o.type) {
    case SdfType::Sphere:
      return sdf::sdSphere(q, o.a);
    case SdfType::Box:
      return sdf::sdBox(q, o.size * 0.5);
    case SdfType::RoundBox:
      return sdf::sdRoundBox(q, o.size * 0.5,
                             std::min(o.a, 0.5 * std::min({o.size.x, o.size.y, o.size.z})));
    case SdfType::Torus:
      return sdf::sdTorus(q, {o.a, o.b});
    case SdfType::Capsule:
      return sdf::sdCapsule(q, 0.5 * o.b, o.a);
    case SdfType::Cylinder:
      return sdf::sdCylinder(q, 0.5 * o.b, o.a);
    case SdfType::Cone:
      return sdf::sdCappedCone(q, 0.5 * o.b, o.a, o.c);
    case SdfType::HexPrism:
      return sdf::sdHexPrism(q, {o.a, 0.5 * o.b});
    case SdfType::Menger:
      return sdf::sdMenger(q, fractalIterations(o));
    case SdfType::Mandelbulb:
      return sdf::sdMandelbulb(q, fractalIterations(o));
    case SdfType::Mandelbox:
      return sdf::sdMandelbox(q, fractalIterations(o));
  }
  return 1e30;
}

double objectDistance(const SdfObjectDesc& o, const glm::dvec3& p) {
  const glm::dvec3 q = objectLocalFromWorld(o) * (p - o.position) / o.scale;
  return localDistance(o, q) * o.scale;
}

double objectBoundRadius(const SdfObjectDesc& o) {
  double r = 0.0;
  switch (o.type) {
    case SdfType::Sphere:
      r = o.a;
      break;
    case SdfType::Box:
    case SdfType::RoundBox:
      r = glm::length(o.size * 0.5);
      break;
    case SdfType::Torus:
      r = o.a + o.b;
      break;
    case SdfType::Capsule:
      r = 0.5 * o.b + o.a;
      break;
    case SdfType::Cylinder:
      r = std::hypot(o.a, 0.5 * o.b);
      break;
    case SdfType::Cone:
      r = std::hypot(std::max(o.a, o.c), 0.5 * o.b);
      break;
    case SdfType::HexPrism:
      r = std::hypot(o.a / std::cos(3.14159265358979 / 6.0), 0.5 * o.b);
      break;
    case SdfType::Menger:
      r = std::sqrt(3.0);
      break;
    case SdfType::Mandelbulb:
      r = 1.25;
      break;
    case SdfType::Mandelbox:
      r = 4.0 * std::sqrt(3.0);
      break;
  }
  // Smooth blends can grow a shape by up to a quarter of the blend radius.
  return r * o.scale * 1.0001 + 0.25 * o.blendMetres + 1e-6;
}

double sceneDistance(const std::vector<SdfObjectDesc>& objects, const glm::dvec3& p) {
  double d = 1e30;
  for (size_t i = 0; i < objects.size(); ++i) {
    const SdfObjectDesc& o = objects[i];
    const double di = objectDistance(o, p);
    if (i == 0) {
      d = di;
      continue;
    }
    switch (o.op) {
      case SdfOp::Union:
        d = sdf::opUnion(d, di);
        break;
      case SdfOp::Subtract:
        d = sdf::opSubtract(d, di);
        break;
      case SdfOp::Intersect:
        d = sdf::opIntersect(d, di);
        break;
      case SdfOp::SmoothUnion:
        d = sdf::opSmoothUnion(d, di, o.blendMetres);
        break;
      case SdfOp::SmoothSubtract:
        d = sdf::opSmoothSubtract(d, di, o.blendMetres);
        break;
      case SdfOp::SmoothIntersect:
        d = sdf::opSmoothIntersect(d, di, o.blendMetres);
        break;
    }
  }
  return d;
}

void placeObjectsOnGround(Scene& scene, const Heightfield& hf, const TerrainFrame& frame) {
  for (SdfObjectDesc& o : scene.objects) {
    if (!o.onGround) continue;
    // The lowest surface point: project many points of the bounding sphere onto the
    // surface (one gradient step lands exactly for an exact SDF), keep the lowest, then
    // refine it by descending along the surface.
    SdfObjectDesc local = o;
    local.position = glm::dvec3(0.0);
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
    o.position.y = surfaceHeight(hf, frame, o.position.x, o.position.z) - lowest;
  }
}

}  // namespace terra
