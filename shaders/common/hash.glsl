// A hash of three 32-bit integers to [0, 1) (PCG3D; Jarzynski & Olano 2020, "Hash
// Functions for GPU Rendering"): the micro-relief's value noise and the vegetation's
// placement both draw from it. In the common subset of GLSL and C++ (src/terrain/
// scatter.h compiles it with real = double), so the CPU places the same trees.
#ifndef TM_FN
#define TM_FN
#endif

TM_FN real pcgHash(uint x, uint y, uint z) {
  x = x * 1664525u + 1013904223u;
  y = y * 1664525u + 1013904223u;
  z = z * 1664525u + 1013904223u;
  x += y * z;
  y += z * x;
  z += x * y;
  x ^= x >> 16u;
  y ^= y >> 16u;
  z ^= z >> 16u;
  x += y * z;
  return real(x >> 8u) * (1.0 / 16777216.0);
}
