// Display transform: exposure, then a tone curve and the sRGB encoding, as written once in
// shaders/common/tonemap.glsl (AgX, the ACES fit, or none). Runs on the CPU after
// readback, so EXR output skips it and stays scene-linear; the viewer runs the same
// source text as GLSL.
#pragma once

#include "core/ids.h"
#include "core/image_io.h"

namespace terra {

enum class ToneMap {
  Aces = ids::kToneMapAces,
  Linear = ids::kToneMapLinear,
  Agx = ids::kToneMapAgx
};

// Rec. 709 luminance of linear RGB: the one set of weights that the exposure, the sun's
// measurement, adaptive sampling and the shaders (common/math.glsl luminance709) use.
inline constexpr double kRec709Luminance[3] = {0.2126, 0.7152, 0.0722};
inline double luminance709(double r, double g, double b) {
  return kRec709Luminance[0] * r + kRec709Luminance[1] * g + kRec709Luminance[2] * b;
}

float srgbEncode(float linear);
float srgbDecode(float encoded);
float acesFilmic(float x);

// RGB(A) linear -> display-encoded [0,1]; alpha passes through. Non-finite values show
// as black.
Image toDisplay(const Image& linear, float exposureStops, ToneMap op);

// Automatic exposure (render.auto_exposure), in stops: what brings the image's
// log-average luminance to middle grey (0.18), the sky included; 0 for an empty or black
// image.
float autoExposureStops(const Image& linear);

}  // namespace terra
