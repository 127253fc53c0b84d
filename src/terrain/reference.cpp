#include "terrain/reference.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "terrain/surface.h"

namespace terra {

bool rayBox(const glm::dvec3& o, const glm::dvec3& d, const glm::dvec3& bmin,
            const glm::dvec3& bmax, double& tEnter, double& tExit) {
  tEnter = -std::numeric_limits<double>::infinity();
  tExit = std::numeric_limits<double>::infinity();
  for (int a = 0; a < 3; ++a) {
    if (d[a] == 0.0) {
      if (o[a] < bmin[a] || o[a] > bmax[a]) return false;
      continue;
    }
    double t0 = (bmin[a] - o[a]) / d[a];
    double t1 = (bmax[a] - o[a]) / d[a];
    if (t0 > t1) std::swap(t0, t1);
    tEnter = std::max(tEnter, t0);
    tExit = std::min(tExit, t1);
  }
  return tEnter <= tExit;
}

static glm::dvec4 cornerHeights(const Heightfield& hf, const TerrainFrame& f, int cx, int cz) {
  return {f.worldHeight(hf.at(cx, cz)), f.worldHeight(hf.at(cx + 1, cz)),
          f.worldHeight(hf.at(cx, cz + 1)), f.worldHeight(hf.at(cx + 1, cz + 1))};
}

namespace {

// The map alone: the cell walk over the surface inside its box.
RayHit intersectMap(const Heightfield& hf, const TerrainFrame& f, const glm::dvec3& o,
                    const glm::dvec3& d, double tMin, double tMax) {
  RayHit result;
  double tEnter, tExit;
  if (!rayBox(o, d, f.boxMin, f.boxMax, tEnter, tExit)) return result;
  double t = std::max(tEnter, tMin);
  const double tEnd = std::min(tExit, tMax);
  if (!(t <= tEnd)) return result;

  const int nx = hf.cellsX(), nz = hf.cellsZ();
  const glm::dvec3 p = o + d * t;
  glm::dvec2 g = (glm::dvec2(p.x, p.z) - f.minCorner) / f.cellMetres;
  int cx = std::clamp(int(std::floor(g.x)), 0, nx - 1);
  int cz = std::clamp(int(std::floor(g.y)), 0, nz - 1);
  const int stepX = d.x > 0 ? 1 : -1, stepZ = d.z > 0 ? 1 : -1;
  const double inf = std::numeric_limits<double>::infinity();
  // t at which the ray leaves the current cell across x and across z.
  auto exitX = [&](int c) {
    if (d.x == 0.0) return inf;
    double edge = f.minCorner.x + (c + (stepX > 0 ? 1 : 0)) * f.cellMetres.x;
    return (edge - o.x) / d.x;
  };
  auto exitZ = [&](int c) {
    if (d.z == 0.0) return inf;
    double edge = f.minCorner.y + (c + (stepZ > 0 ? 1 : 0)) * f.cellMetres.y;
    return (edge - o.z) / d.z;
  };
  double tx = exitX(cx), tz = exitZ(cz);
  const glm::dvec2 duvds = glm::dvec2(d.x, d.z) / f.cellMetres;

  while (true) {
    ++result.cellsVisited;
    const double tCellEnd = std::min({tx, tz, tEnd});
    const double sLen = std::max(tCellEnd - t, 0.0);
    const glm::dvec3 q = o + d * t;
    const glm::dvec2 cellMin = f.minCorner + glm::dvec2(cx, cz) * f.cellMetres;
    const glm::dvec2 uv0 = (glm::dvec2(q.x, q.z) - cellMin) / f.cellMetres;
    const glm::dvec4 h = cornerHeights(hf, f, cx, cz);
    const double s = surface::patchFirstHit(h, uv0, duvds, q.y, d.y, sLen);
    if (s >= 0.0) {
      result.hit = true;
      result.t = t + s;
      result.cellX = cx;
      result.cellZ = cz;
      result.uv = glm::clamp(uv0 + duvds * s, 0.0, 1.0);
      return result;
    }
    if (tCellEnd >= tEnd) return result;
    t = tCellEnd;
    if (tx <= tz) {
      cx += stepX;
      tx = exitX(cx);
    } else {
      cz += stepZ;
      tz = exitZ(cz);
    }
    if (cx < 0 || cx >= nx || cz < 0 || cz >= nz) return result;
  }
}

// The skirt's apron, y = boxMin.y outside the map's rectangle, for a ray that missed the
// map: inside the map the surface lies above the apron's plane, so a ray that crosses the
// plane there has met the map first.
RayHit intersectApron(const TerrainFrame& f, const glm::dvec3& o, const glm::dvec3& d, double tMin,
                      double tMax) {
  RayHit result;
  const double floorY = f.boxMin.y;
  const glm::dvec3 start = o + d * tMin;
  const bool outside =
      start.x < f.boxMin.x || start.x > f.boxMax.x || start.z < f.boxMin.z || start.z > f.boxMax.z;
  double t = -1.0;
  if (start.y <= floorY)
    t = outside ? tMin : -1.0;  // starts in the ground beyond the map
  else if (d.y < 0.0)
    t = tMin + (floorY - start.y) / d.y;
  if (t >= tMin && t <= tMax) {
    result.hit = true;
    result.t = t;
    result.onApron = true;
  }
  return result;
}

// terrain.edge = clamp: beyond the map each border sample's height continues outwards
// (the bilinear surface clamped to the map: surfaceHeight's rule), and the corner's in
// the quadrants beyond a corner. The ray's stretch outside the map is cut where it
// crosses the lines through the map's sides; in a corner quadrant the ground is flat, in
// a strip beside a side it is the border's profile, linear across each border cell, so
// the ray meets it on each cell's stretch where a linear function crosses zero.
RayHit intersectClamp(const Heightfield& hf, const TerrainFrame& f, const glm::dvec3& o,
                      const glm::dvec3& d, double tMin, double tMax) {
  RayHit result;
  const glm::dvec2 lo = f.minCorner;
  const glm::dvec2 hi = f.minCorner + f.cellMetres * glm::dvec2(hf.cellsX(), hf.cellsZ());
  std::vector<double> cuts = {tMin};
  for (int a = 0; a < 2; ++a) {
    const double oa = a == 0 ? o.x : o.z, da = a == 0 ? d.x : d.z;
    if (da == 0.0) continue;
    for (double bound : {lo[a], hi[a]}) {
      const double t = (bound - oa) / da;
      if (t > tMin && t < tMax) cuts.push_back(t);
    }
  }
  std::sort(cuts.begin(), cuts.end());
  cuts.push_back(tMax);
  auto hitAt = [&](double t, const glm::dvec3& normal) {
    result.hit = true;
    result.t = t;
    result.onClamp = true;
    result.clampNormal = glm::normalize(normal);
    return result;
  };
  for (size_t k = 0; k + 1 < cuts.size(); ++k) {
    const double t0 = cuts[k], t1 = cuts[k + 1];
    if (!(t1 > t0) && !(k == 0 && t1 == t0)) continue;
    const double tMid = std::isinf(t1) ? t0 + 1.0 : 0.5 * (t0 + t1);
    const double mx = o.x + d.x * tMid, mz = o.z + d.z * tMid;
    const bool outX = mx < lo.x || mx > hi.x, outZ = mz < lo.y || mz > hi.y;
    if (!outX && !outZ) continue;  // over the map: intersectMap's
    if (outX && outZ) {
      const int i = mx < lo.x ? 0 : hf.cellsX(), j = mz < lo.y ? 0 : hf.cellsZ();
      const double fa = o.y + d.y * t0 - f.worldHeight(hf.at(i, j));
      if (fa <= 0.0) return hitAt(t0, {0.0, 1.0, 0.0});
      if (d.y < 0.0 && t0 + fa / -d.y <= t1) return hitAt(t0 + fa / -d.y, {0.0, 1.0, 0.0});
      continue;
    }
    // A strip: the profile runs along axis a (z beside the x sides, x beside the z sides).
    const int a = outX ? 1 : 0;
    const int cells = a == 1 ? hf.cellsZ() : hf.cellsX();
    const int fixedIndex = outX ? (mx < lo.x ? 0 : hf.cellsX()) : (mz < lo.y ? 0 : hf.cellsZ());
    auto height = [&](int n) {
      return f.worldHeight(a == 1 ? hf.at(fixedIndex, n) : hf.at(n, fixedIndex));
    };
    const double cell = f.cellMetres[a];
    const double ua = ((a == 1 ? o.z : o.x) - lo[a]) / cell, du = (a == 1 ? d.z : d.x) / cell;
    double ta = t0;
    int c = std::clamp(int(std::floor(ua + du * t0)), 0, cells - 1);
    if (du < 0.0 && ua + du * t0 == double(c) && c > 0) --c;  // leaving the cell below
    for (;;) {
      const double u = std::clamp(ua + du * ta, double(c), double(c + 1));
      const double h0 = height(c), h1 = height(c + 1);
      const double fa = o.y + d.y * ta - (h0 + (h1 - h0) * (u - c));
      const glm::dvec3 normal = a == 1 ? glm::dvec3(0.0, 1.0, -(h1 - h0) / cell)
                                       : glm::dvec3(-(h1 - h0) / cell, 1.0, 0.0);
      if (fa <= 0.0) return hitAt(ta, normal);
      const double tNext = du > 0.0   ? (double(c + 1) - ua) / du
                           : du < 0.0 ? (double(c) - ua) / du
                                      : std::numeric_limits<double>::infinity();
      const double tb = std::min(tNext, t1);
      const double slope = d.y - (h1 - h0) * du;  // df/dt within the cell
      if (slope < 0.0 && ta + fa / -slope <= tb) return hitAt(ta + fa / -slope, normal);
      if (tb >= t1) break;
      ta = tb;
      c += du > 0.0 ? 1 : -1;
      if (c < 0 || c >= cells) break;
    }
  }
  return result;
}

}  // namespace

RayHit intersectTerrainReference(const Heightfield& hf, const TerrainFrame& f, const glm::dvec3& o,
                                 const glm::dvec3& d, double tMin, double tMax) {
  RayHit hit = intersectMap(hf, f, o, d, tMin, tMax);
  if (f.edge == TerrainEdge::Clamp) {
    // Beyond the map, up to the map's own hit: the ray may meet the clamped ground first
    // (a ray entering a side below the border has).
    RayHit beyond = intersectClamp(hf, f, o, d, tMin, hit.hit ? hit.t : tMax);
    beyond.cellsVisited = hit.cellsVisited;
    return beyond.hit ? beyond : hit;
  }
  if (hit.hit || f.edge != TerrainEdge::Skirt) return hit;
  RayHit apron = intersectApron(f, o, d, tMin, tMax);
  apron.cellsVisited = hit.cellsVisited;
  return apron;
}

glm::dvec3 referenceNormal(const Heightfield& hf, const TerrainFrame& f, const RayHit& hit) {
  if (hit.onApron) return {0.0, 1.0, 0.0};
  if (hit.onClamp) return hit.clampNormal;
  glm::dvec2 grad = surface::patchGradient(cornerHeights(hf, f, hit.cellX, hit.cellZ), hit.uv);
  return glm::normalize(glm::dvec3(-grad.x / f.cellMetres.x, 1.0, -grad.y / f.cellMetres.y));
}

}  // namespace terra
