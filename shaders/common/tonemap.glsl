// The display transforms, written once: compiled as GLSL by render/display.frag (the
// viewer) and as C++ by src/core/tonemap.cpp (headless output), so that a saved PNG
// and the window show the same image. Input is scene-linear Rec.709 radiance after
// exposure; output is display-encoded sRGB in [0, 1].
//  - aces: the ACES filmic curve fitted per channel by Narkowicz (2015), then sRGB.
//  - agx: AgX (Sobotka, 2022), the base look, through the polynomial fit of its
//    sigmoid by Wrensch (2023): an inset towards the achromatic axis, a log2 encoding
//    over [-12.47, 4.03] stops about middle grey, the sigmoid, and the outset. Bright
//    saturated light desaturates towards white instead of clipping to a hue (a red sun
//    stays a sun, not a red disc), and its output is already display-encoded.
//  - linear: sRGB of the clamped radiance.
// Keep it in the common subset of GLSL and C++ (glm): float literals with f, no
// swizzle writes, no out parameters.
#ifndef TM_FN
#define TM_FN
#endif

TM_FN float acesFilmic(float x) {
  float a = 2.51f, b = 0.03f, c = 2.43f, d = 0.59f, e = 0.14f;
  return clamp((x * (a * x + b)) / (x * (c * x + d) + e), 0.0f, 1.0f);
}

TM_FN float srgbEncode(float x) {
  x = clamp(x, 0.0f, 1.0f);
  return x <= 0.0031308f ? 12.92f * x : 1.055f * pow(x, 1.0f / 2.4f) - 0.055f;
}

TM_FN vec3 agxDisplay(vec3 linear) {
  // Column-major, as GLSL's and glm's mat3 constructors both read their arguments.
  mat3 inset = mat3(0.842479062253094f, 0.0423282422610123f, 0.0423756549057051f,  //
                    0.0784335999999992f, 0.878468636469772f, 0.0784336f,           //
                    0.0792237451477643f, 0.0791661274605434f, 0.879142973793104f);
  mat3 outset = mat3(1.19687900512017f, -0.0528968517574562f, -0.0529716355144438f,  //
                     -0.0980208811401368f, 1.15190312990417f, -0.0980434501171241f,  //
                     -0.0990297440797205f, -0.0989611768448433f, 1.15107367264116f);
  float minEv = -12.47393f, maxEv = 4.026069f;
  vec3 x = inset * max(linear, vec3(1e-10f));
  x = clamp((log2(x) - minEv) / (maxEv - minEv), 0.0f, 1.0f);
  vec3 x2 = x * x;
  vec3 x4 = x2 * x2;
  vec3 s = 15.5f * x4 * x2 - 40.14f * x4 * x + 31.96f * x4 - 6.868f * x2 * x + 0.4298f * x2 + 0.1191f * x -
           vec3(0.00232f);
  return clamp(outset * s, 0.0f, 1.0f);
}

// op: kToneMapAces, kToneMapAgx or kToneMapLinear (common/ids.glsl).
TM_FN vec3 displayTransform(vec3 linear, int op) {
  if (op == kToneMapAgx) return agxDisplay(linear);
  vec3 c = linear;
  if (op == kToneMapAces) c = vec3(acesFilmic(c.x), acesFilmic(c.y), acesFilmic(c.z));
  return vec3(srgbEncode(c.x), srgbEncode(c.y), srgbEncode(c.z));
}
