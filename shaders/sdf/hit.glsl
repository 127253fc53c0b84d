// What tracing the SDF objects returns; shared by sdf/scene.glsl and, for scenes
// without objects, sdf/no_objects.glsl.
struct SdfHit {
  bool hit;
  float t;       // metres along the ray
  int material;  // index into the Objects block's materials
  int group;
  int steps;
};

// What the path does where it meets an object (objectInteraction).
const int kPathContinues = 0;  // it goes on: ro, rd and the throughput were updated
const int kPathOpaque = 1;     // it ends at an opaque surface, to be shaded
const int kPathSegment = 2;    // it ends with a known radiance
