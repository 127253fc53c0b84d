// A scene without SDF objects (no HAS_SDF): the trace always misses and the path never
// meets an object, so the bounce loop is written once for both kinds of scene and the
// compiler drops the object branch here.
#include "sdf/hit.glsl"

SdfHit traceObjects(vec3 ro, vec3 rd, float tMax, int budget, int insideGroup) {
  return SdfHit(false, kBig, 0, 0, 0);
}

int objectInteraction(SdfHit object, bool exiting, int iteration, vec3 rdDx, vec3 rdDy,
                      inout vec3 ro, inout vec3 rd, inout vec3 radiance, inout vec3 throughput,
                      inout int bounce, inout int insideGroup, inout int insideMaterial,
                      out Surface surface, out vec3 segment, out float tSegment) {
  segment = vec3(0.0);
  tSegment = kBig;
  return kPathSegment;
}

void objectAov(SdfHit object, vec3 ro, vec3 rd, out vec3 n, out vec3 albedo) {
  n = vec3(0.0);
  albedo = vec3(0.0);
}
