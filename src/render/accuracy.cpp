#include "render/accuracy.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <mutex>

#include "core/clock.h"
#include "core/error.h"
#include "core/parallel.h"
#include "sdf/sdf_scene.h"
#include "terrain/reference.h"
#include "terrain/scatter.h"

namespace terra {

glm::dvec3 primaryRayDirection(const CameraBasis& cam, int x, int y, int width, int height) {
  // Mirror the shader: gl_FragCoord.y counts from the bottom.
  const float px = float(x) + 0.5f, py = float(height - 1 - y) + 0.5f;
  const float ndcX = px / float(width) * 2.0f - 1.0f, ndcY = py / float(height) * 2.0f - 1.0f;
  const float aspect = float(width) / float(height);
  const glm::vec3 f(cam.forward), r(cam.right), u(cam.up);
  const float tx = float(cam.tanHalfFovY * aspect), ty = float(cam.tanHalfFovY);
  return glm::dvec3(glm::normalize(f + r * (ndcX * tx) + u * (ndcY * ty)));
}

namespace {

// Counts one pixel where the reference and the GPU disagree: a hole (marked red) or a
// false hit (magenta) when the disagreement is beyond doubt, ambiguous otherwise. True
// when both hit, for the caller to compare depths.
bool classifyPixel(HitCounts& c, bool refHit, bool gpuHit, bool robustHit, bool robustMiss,
                   float* px) {
  ++c.pixels;
  c.referenceHits += refHit;
  c.gpuHits += gpuHit;
  if (refHit && !gpuHit) {
    if (!robustHit) return ++c.grazing, false;
    ++c.holes;
    if (px) px[0] = 1.0f;
    return false;
  }
  if (!refHit && gpuHit) {
    if (!robustMiss) return ++c.grazing, false;
    ++c.falseHits;
    if (px) px[0] = px[2] = 1.0f;
    return false;
  }
  return refHit && gpuHit;
}

}  // namespace

AccuracyReport measureAccuracy(const Scene& scene, const Heightfield& hf, const TerrainFrame& frame,
                               const Image& aux, Image* errorImage) {
  const int W = aux.width, H = aux.height;
  TM_CHECK(aux.channels == 4 && W > 0 && H > 0);
  const CameraBasis cam = makeCamera(scene.camera);
  const double cell = std::min(frame.cellMetres.x, frame.cellMetres.y);
  if (errorImage) *errorImage = makeImage(W, H, 3);
  // The landscape's first surface: the terrain, or a crown of its vegetation before it.
  auto landscape = [&](const glm::dvec3& o, const glm::dvec3& d) {
    RayHit hit = intersectTerrainReference(hf, frame, o, d);
    if (scene.terrain.scatter.empty()) return hit;
    const TreeRayHit tree =
        intersectTreesReference(scene.terrain, hf, frame, o, d, hit.hit ? hit.t : 1e30);
    if (tree.hit) {
      hit = RayHit{};
      hit.hit = true;
      hit.t = tree.t;
    }
    return hit;
  };
  struct Partial {
    AccuracyReport r;
    double sumM = 0, sumRel = 0;
    long both = 0;
  };
  std::mutex mu;
  Partial total;
  parallelRows(H, [&](int y) {
    Partial p;
    for (int x = 0; x < W; ++x) {
      const glm::dvec3 d = primaryRayDirection(cam, x, y, W, H);
      const glm::dvec3 o = cam.position;
      const float gpuT = aux.at(x, y, 0);
      const bool gpuHit = gpuT >= 0.0f;
      RayHit ref = landscape(o, d);
      const double eps = 1e-4 + 1e-5 * (ref.hit ? ref.t : std::max(double(gpuT), 0.0));
      // Two unit directions across the ray.
      const glm::dvec3 across =
          glm::normalize(std::abs(d.y) < 0.9 ? glm::cross(d, glm::dvec3(0, 1, 0))
                                             : glm::cross(d, glm::dvec3(1, 0, 0)));
      const glm::dvec3 shifts[4] = {across, -across, glm::cross(across, d), -glm::cross(across, d)};
      int shiftedHits = 0;
      double tLo = ref.hit ? ref.t : 1e300, tHi = ref.hit ? ref.t : -1e300;
      for (const glm::dvec3& s : shifts) {
        const RayHit h = landscape(o + s * eps, d);
        if (!h.hit) continue;
        ++shiftedHits;
        tLo = std::min(tLo, h.t);
        tHi = std::max(tHi, h.t);
      }
      const bool robustHit = ref.hit && shiftedHits == 4;
      const bool robustMiss = !ref.hit && shiftedHits == 0;
      float* px = errorImage ? &errorImage->pixels[(size_t(y) * W + x) * 3] : nullptr;
      if (classifyPixel(p.r, ref.hit, gpuHit, robustHit, robustMiss, px)) {
        const double err = std::max({tLo - double(gpuT), double(gpuT) - tHi, 0.0});
        const double rel = err / std::max(ref.t, 1e-9);
        p.r.depthErrorMaxMetres = std::max(p.r.depthErrorMaxMetres, err);
        p.r.depthErrorMaxRelative = std::max(p.r.depthErrorMaxRelative, rel);
        p.sumM += err;
        p.sumRel += rel;
        ++p.both;
        if (px) px[0] = px[1] = px[2] = float(std::min(1.0, err / cell / 0.05)) * 0.9f + 0.1f;
      }
    }
    std::lock_guard<std::mutex> lock(mu);
    AccuracyReport& t = total.r;
    t += p.r;
    t.depthErrorMaxMetres = std::max(t.depthErrorMaxMetres, p.r.depthErrorMaxMetres);
    t.depthErrorMaxRelative = std::max(t.depthErrorMaxRelative, p.r.depthErrorMaxRelative);
    total.sumM += p.sumM;
    total.sumRel += p.sumRel;
    total.both += p.both;
  });
  AccuracyReport r = total.r;
  if (total.both > 0) {
    r.depthErrorMeanMetres = total.sumM / double(total.both);
    r.depthErrorMeanRelative = total.sumRel / double(total.both);
  }
  r.depthErrorMaxTexels = r.depthErrorMaxMetres / cell;
  r.depthErrorMeanTexels = r.depthErrorMeanMetres / cell;
  return r;
}

namespace {

struct ObjectReferenceHit {
  bool hit = false;
  double t = 0.0;             // metres, the first sign change, bisected
  double minDistance = 1e30;  // the least distance sampled before the hit (clearance)
  double deepest = 0.0;       // the most negative distance sampled after it
};

ObjectReferenceHit objectReference(const std::vector<SdfObjectDesc>& objects,
                                   const std::vector<SdfGroup>& groups, const glm::dvec3& o,
                                   const glm::dvec3& d, double tMax, double footprintPerMetre) {
  ObjectReferenceHit best;
  for (const SdfGroup& g : groups) {
    const glm::dvec3 oc = o - g.centre;
    // The GPU may stop up to its tolerance outside a surface that touches the bounding
    // sphere: the clearance of such a ray is measured in a sphere grown by twice it.
    const double radius =
        g.radius + 2.0 * (1e-4 + 0.2 * footprintPerMetre * (glm::length(oc) + g.radius));
    const double b = glm::dot(oc, d), c = glm::dot(oc, oc) - radius * radius;
    const double disc = b * b - c;
    if (disc < 0.0) continue;
    const double t0 = std::max(-b - std::sqrt(disc), 0.0);
    const double t1 = std::min(-b + std::sqrt(disc), best.hit ? best.t : tMax);
    double t = t0, prevT = t0;
    const double startD = groupSample(objects, g, o + d * t).distance;
    bool crossed = startD <= 0.0;
    double hitT = t0, deepest = std::min(startD, 0.0), clearance = std::max(startD, 0.0);
    while (t < t1) {
      t = std::min(t + std::max(1e-3, footprintPerMetre * t / 8.0), t1);
      const double dist = groupSample(objects, g, o + d * t).distance;
      if (!crossed && dist <= 0.0) {
        double lo = prevT, hi = t;
        for (int k = 0; k < 48; ++k) {
          const double mid = 0.5 * (lo + hi);
          (groupSample(objects, g, o + d * mid).distance > 0.0 ? lo : hi) = mid;
        }
        crossed = true;
        hitT = hi;
      }
      if (crossed) {
        deepest = std::min(deepest, dist);
        // Deep enough to be robust: no need to walk the rest of the span.
        if (-deepest > footprintPerMetre * hitT) break;
      } else {
        clearance = std::min(clearance, dist);
      }
      prevT = t;
    }
    if (crossed && (!best.hit || hitT < best.t)) {
      best.hit = true;
      best.t = hitT;
      best.deepest = deepest;
    }
    best.minDistance = std::min(best.minDistance, clearance);
  }
  return best;
}

}  // namespace

ObjectAccuracyReport measureObjectAccuracy(const Scene& scene, const Heightfield& hf,
                                           const TerrainFrame& frame, const Image& aux,
                                           Image* errorImage) {
  const auto start = std::chrono::steady_clock::now();
  const int W = aux.width, H = aux.height;
  TM_CHECK(aux.channels == 4 && W > 0 && H > 0);
  const CameraBasis cam = makeCamera(scene.camera);
  const std::vector<SdfGroup> groups = sdfGroups(scene.objects);
  // The pixel footprint per metre of distance, 2 tan(fovY / 2) / height.
  const double footprintPerMetre = 2.0 * cam.tanHalfFovY / double(H);
  if (errorImage) *errorImage = makeImage(W, H, 3);
  std::mutex mu;
  ObjectAccuracyReport total;
  double sumM = 0.0, sumPx = 0.0;
  long both = 0;
  parallelRows(H, [&](int y) {
    ObjectAccuracyReport r;
    double sm = 0.0, sp = 0.0;
    long nb = 0;
    for (int x = 0; x < W; ++x) {
      const glm::dvec3 d = primaryRayDirection(cam, x, y, W, H);
      const RayHit terrain = intersectTerrainReference(hf, frame, cam.position, d);
      const ObjectReferenceHit ref =
          objectReference(scene.objects, groups, cam.position, d, terrain.hit ? terrain.t : 1e30,
                          footprintPerMetre);
      const float gpuT = aux.at(x, y, 3);
      const bool gpuHit = gpuT >= 0.0f;
      const double tAt = ref.hit ? ref.t : std::max(double(gpuT), 0.0);
      const double tol = 1e-4 + 0.2 * footprintPerMetre * tAt;
      float* px = errorImage ? &errorImage->pixels[(size_t(y) * W + x) * 3] : nullptr;
      // Where an object meets the ground the two surfaces lie within the tolerance of
      // each other, and either may be seen first.
      const bool atContact = ref.hit && terrain.hit && terrain.t - ref.t < 2.0 * tol;
      const bool robustHit = -ref.deepest > tol && !atContact;
      const bool robustMiss = ref.minDistance > 2.0 * tol;
      if (classifyPixel(r, ref.hit, gpuHit, robustHit, robustMiss, px)) {
        const double err = std::abs(double(gpuT) - ref.t);
        const double errPx = err / std::max(footprintPerMetre * ref.t, 1e-12);
        r.depthErrorMaxMetres = std::max(r.depthErrorMaxMetres, err);
        r.depthErrorMaxPixels = std::max(r.depthErrorMaxPixels, errPx);
        sm += err;
        sp += errPx;
        ++nb;
        if (px) px[0] = px[1] = px[2] = float(std::min(1.0, errPx / 0.1)) * 0.9f + 0.1f;
      }
    }
    std::lock_guard<std::mutex> lock(mu);
    total += r;
    total.depthErrorMaxMetres = std::max(total.depthErrorMaxMetres, r.depthErrorMaxMetres);
    total.depthErrorMaxPixels = std::max(total.depthErrorMaxPixels, r.depthErrorMaxPixels);
    sumM += sm;
    sumPx += sp;
    both += nb;
  });
  if (both > 0) {
    total.depthErrorMeanMetres = sumM / double(both);
    total.depthErrorMeanPixels = sumPx / double(both);
  }
  total.referenceMs = msSince(start);
  return total;
}

}  // namespace terra
