#include "render/accuracy.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <mutex>
#include <thread>

#include "core/error.h"
#include "terrain/reference.h"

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

AccuracyReport measureAccuracy(const Scene& scene, const Heightfield& hf, const TerrainFrame& frame,
                               const Image& aux, Image* errorImage) {
  const int W = aux.width, H = aux.height;
  TM_CHECK(aux.channels == 4 && W > 0 && H > 0);
  const CameraBasis cam = makeCamera(scene.camera);
  const double cell = std::min(frame.cellMetres.x, frame.cellMetres.y);
  if (errorImage) {
    errorImage->width = W;
    errorImage->height = H;
    errorImage->channels = 3;
    errorImage->pixels.assign(size_t(W) * H * 3, 0.0f);
  }
  struct Partial {
    AccuracyReport r;
    double sumM = 0, sumRel = 0;
    long both = 0;
  };
  std::mutex mu;
  Partial total;
  std::atomic<int> nextRow{0};
  auto worker = [&] {
    Partial p;
    for (int y; (y = nextRow.fetch_add(1)) < H;) {
      for (int x = 0; x < W; ++x) {
        const glm::dvec3 d = primaryRayDirection(cam, x, y, W, H);
        const glm::dvec3 o = cam.position;
        const float gpuT = aux.at(x, y, 0);
        const bool gpuHit = gpuT >= 0.0f;
        RayHit ref = intersectTerrainReference(hf, frame, o, d);
        const double eps = 1e-4 + 1e-5 * (ref.hit ? ref.t : std::max(double(gpuT), 0.0));
        const bool robustHit =
            ref.hit && intersectTerrainReference(hf, frame, o + glm::dvec3(0, eps, 0), d).hit;
        const bool robustMiss =
            !ref.hit && !intersectTerrainReference(hf, frame, o - glm::dvec3(0, eps, 0), d).hit;
        ++p.r.pixels;
        if (ref.hit) ++p.r.referenceHits;
        if (gpuHit) ++p.r.gpuHits;
        float* px = errorImage ? &errorImage->pixels[(size_t(y) * W + x) * 3] : nullptr;
        if (ref.hit && !gpuHit) {
          if (robustHit) {
            ++p.r.holes;
            if (px) px[0] = 1.0f;
          } else {
            ++p.r.grazing;
          }
        } else if (!ref.hit && gpuHit) {
          if (robustMiss) {
            ++p.r.falseHits;
            if (px) px[0] = px[2] = 1.0f;
          } else {
            ++p.r.grazing;
          }
        } else if (ref.hit && gpuHit) {
          const double err = std::abs(double(gpuT) - ref.t);
          const double rel = err / std::max(ref.t, 1e-9);
          p.r.depthErrorMaxMetres = std::max(p.r.depthErrorMaxMetres, err);
          p.r.depthErrorMaxRelative = std::max(p.r.depthErrorMaxRelative, rel);
          p.sumM += err;
          p.sumRel += rel;
          ++p.both;
          if (px) px[0] = px[1] = px[2] = float(std::min(1.0, err / cell / 0.05)) * 0.9f + 0.1f;
        }
      }
    }
    std::lock_guard<std::mutex> lock(mu);
    AccuracyReport& t = total.r;
    t.pixels += p.r.pixels;
    t.referenceHits += p.r.referenceHits;
    t.gpuHits += p.r.gpuHits;
    t.holes += p.r.holes;
    t.falseHits += p.r.falseHits;
    t.grazing += p.r.grazing;
    t.depthErrorMaxMetres = std::max(t.depthErrorMaxMetres, p.r.depthErrorMaxMetres);
    t.depthErrorMaxRelative = std::max(t.depthErrorMaxRelative, p.r.depthErrorMaxRelative);
    total.sumM += p.sumM;
    total.sumRel += p.sumRel;
    total.both += p.both;
  };
  const int n = int(std::max(1u, std::thread::hardware_concurrency()));
  std::vector<std::thread> pool;
  for (int i = 0; i < n; ++i) pool.emplace_back(worker);
  for (auto& th : pool) th.join();
  AccuracyReport r = total.r;
  if (total.both > 0) {
    r.depthErrorMeanMetres = total.sumM / double(total.both);
    r.depthErrorMeanRelative = total.sumRel / double(total.both);
  }
  r.depthErrorMaxTexels = r.depthErrorMaxMetres / cell;
  r.depthErrorMeanTexels = r.depthErrorMeanMetres / cell;
  return r;
}

}  // namespace terra
