#include "terrain/reference.h"

#include <algorithm>
#include <cmath>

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

}  // namespace

RayHit intersectTerrainReference(const Heightfield& hf, const TerrainFrame& f, const glm::dvec3& o,
                                 const glm::dvec3& d, double tMin, double tMax) {
  RayHit hit = intersectMap(hf, f, o, d, tMin, tMax);
  if (hit.hit || f.edge != TerrainEdge::Skirt) return hit;
  RayHit apron = intersectApron(f, o, d, tMin, tMax);
  apron.cellsVisited = hit.cellsVisited;
  return apron;
}

glm::dvec3 referenceNormal(const Heightfield& hf, const TerrainFrame& f, const RayHit& hit) {
  if (hit.onApron) return {0.0, 1.0, 0.0};
  glm::dvec2 grad = surface::patchGradient(cornerHeights(hf, f, hit.cellX, hit.cellZ), hit.uv);
  return glm::normalize(glm::dvec3(-grad.x / f.cellMetres.x, 1.0, -grad.y / f.cellMetres.y));
}

}  // namespace terra
