// Display transform: exposure, then the ACES filmic fit of Narkowicz (2015), then the
// sRGB transfer function. Runs on the CPU after readback, so EXR output skips it and
// stays scene-linear.
#pragma once

#include "core/image_io.h"

namespace terra {

enum class ToneMap { Aces, Linear };

float srgbEncode(float linear);
float srgbDecode(float encoded);
float acesFilmic(float x);

// RGB(A) linear -> display-encoded [0,1]; alpha passes through.
Image toDisplay(const Image& linear, float exposureStops, ToneMap op);

}  // namespace terra
