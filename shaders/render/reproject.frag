#version 450 core
// The viewer's temporal reprojection (render/reprojection.h): a moving frame traces one
// pixel of each uBlock x uBlock block (the interleaved frame, at uOffsets in the block, a
// different one each frame) and takes the others from the previous resolved frame,
// reprojected through the camera's motion with the depth of the fresh neighbours, as
// checkerboard and temporally interleaved renderers do (for example Quilez's
// "Rainforest" reprojection, and Yang, Nehab, Sander, Sitthi-amorn, Lawrence & Hoppe,
// "Amortized supersampling", SIGGRAPH Asia 2009, for the validation by reprojection).
//
// The fresh neighbours' nearest and farthest depths are the candidates: each is carried
// to the history and refined to where the history's surface meets this pixel's ray. A
// history is taken only if that surface point lies on the ray: projected back into this
// frame it must land within kTolerancePixels of the pixel's centre (a disoccluded
// pixel's history shows another surface, which lands elsewhere). If both pass, the
// nearer wins (an occluder that moved in front). A pixel with no valid history is
// interpolated from the fresh samples around it. The history's colour is resampled
// sharply (Catmull-Rom) inside a surface and bilinearly over the texels of the chosen
// surface at an edge, so that the edge does not bleed into what lies behind it.
//
// The pass must cost little beside the interleaved trace (llvmpipe runs a loop until its
// slowest lane ends): two candidates, two refinements, about 30 texel reads a pixel.
#include "common/ids.glsl"
#include "common/math.glsl"

layout(binding = kUnitReprojectFresh) uniform sampler2D uFresh;        // rgb: the interleaved frame's sample; a: 1
layout(binding = kUnitReprojectFreshAux) uniform sampler2D uFreshAux;  // the renderer's record (kAux*)
// The previous resolved frame: rgb, and in a the distance of its surface, metres from its
// eye along the pixel's ray, kSky, or kUntraced (one texture: every read gets both).
layout(binding = kUnitReprojectHistory) uniform sampler2D uHistory;

layout(location = 1) uniform int uHaveHistory;
layout(location = 2) uniform vec4 uNowRight;  // the camera now: unit axes; w = tan of the half field of view
layout(location = 3) uniform vec4 uNowUp;
layout(location = 4) uniform vec3 uNowForward;
layout(location = 5) uniform vec4 uThenRight;  // the camera of the history
layout(location = 6) uniform vec4 uThenUp;
layout(location = 7) uniform vec3 uThenForward;
layout(location = 8) uniform vec3 uThenEye;  // the history's eye, metres from the eye now
layout(location = 9) uniform vec2 uSize;     // the image now, pixels (the history's may differ)
layout(location = 10) uniform int uBlock;    // the block's side, pixels (2 to 4)
// The rows of uFresh this frame traced: uTracedRows.y of them from row uTracedRows.x up,
// wrapping past the top (all of them unless the frame ran out of time). The others hold
// no samples: their pixels are taken from the history alone, by the history's own depth.
layout(location = 11) uniform ivec2 uTracedRows;
// The fresh pixel of each block, per band of uBandRows rows of uFresh from the bottom (each
// band keeps its own turn in the block's order).
layout(location = 12) uniform ivec2 uOffsets[kReprojectBands];
layout(location = 16) uniform int uBandRows;

layout(location = 0) out vec4 outColourDistance;  // as uHistory

const float kTolerancePixels = 0.5;
const float kSky = -1.0;
// A pixel interpolated from its fresh neighbours: never taken as history, so that what
// interpolation guessed is not carried on as if it had been traced.
const float kUntraced = -2.0;

// The ray through an image position (pixels from the bottom left), as render/terrain.frag
// makes it.
vec3 rayThrough(vec2 pixel, vec2 size, vec4 right, vec4 up, vec3 forward) {
  vec2 ndc = pixel / size * 2.0 - 1.0;
  return normalize(forward + right.xyz * (ndc.x * right.w) + up.xyz * (ndc.y * up.w));
}

// The image position of a point relative to a camera's eye (a direction projects the
// same way); false behind it.
bool imagePosition(vec3 q, vec2 size, vec4 right, vec4 up, vec3 forward, out vec2 pixel) {
  float z = dot(q, forward);
  if (z <= 1e-6 * length(q)) return false;
  vec2 ndc = vec2(dot(q, right.xyz) / (z * right.w), dot(q, up.xyz) / (z * up.w));
  pixel = (ndc * 0.5 + 0.5) * size;
  return true;
}

bool sameSurface(float d, float reference) {
  return reference < 0.0 ? d < 0.0 : (d >= 0.0 && abs(d - reference) <= 0.1 * reference);
}

// The 2x2 history texels around image position `at` (pixels): their distances and
// bilinear weights, and the surface of the texel under `at`, which the rest must match
// (distance within 10%, or sky alike) to count.
struct HistoryFootprint {
  ivec2 lo;
  vec4 d, w;  // texels lo, lo + x, lo + y, lo + xy: their distances, and weights
  float surface;
};

HistoryFootprint historyFootprint(vec2 at) {
  HistoryFootprint fp;
  vec2 texel = at - 0.5;
  fp.lo = ivec2(floor(texel));
  vec2 f = texel - vec2(fp.lo);
  // The four distances in one read (gather orders them lo + y, lo + xy, lo + x, lo); the
  // colours only for the footprint taken, in historyColour.
  vec4 g = textureGather(uHistory, (vec2(fp.lo) + 1.0) / vec2(textureSize(uHistory, 0)), 3);
  fp.d = g.wzxy;
  fp.w = vec4((1.0 - f.x) * (1.0 - f.y), f.x * (1.0 - f.y), (1.0 - f.x) * f.y, f.x * f.y);
  // The surface: the nearest traced texel's. (Not simply the nearest texel's: where
  // blocks are sparse, an interpolated texel under `at` would break the chain that
  // carries a surface from frame to frame as it moves across the image, and a turning
  // camera left whole regions interpolated. The candidate's check on the pixel's ray
  // still rejects a surface that does not belong.) Selects and vector compares, not
  // indices: llvmpipe spills dynamically indexed vectors and arrays to memory.
  vec4 traced = fp.w * vec4(greaterThan(fp.d, vec4(kUntraced * 0.75)));
  float most = max(max(traced.x, traced.y), max(traced.z, traced.w));
  fp.surface = most <= 0.0        ? kUntraced
               : traced.x == most ? fp.d.x
               : traced.y == most ? fp.d.y
               : traced.z == most ? fp.d.z
                                  : fp.d.w;
  vec4 same = fp.surface < 0.0 ? vec4(lessThan(fp.d, vec4(0.0))) * vec4(greaterThan(fp.d, vec4(kUntraced * 0.75)))
                               : vec4(greaterThanEqual(fp.d, vec4(0.0))) *
                                     vec4(lessThanEqual(abs(fp.d - fp.surface), vec4(0.1 * fp.surface)));
  fp.w *= same;
  float sum = fp.w.x + fp.w.y + fp.w.z + fp.w.w;
  fp.w = sum > 0.0 ? fp.w / sum : vec4(1.0, 0.0, 0.0, 0.0);  // the surface's texel counts
  return fp;
}

// The history surface's distance at the footprint: interpolated over its texels.
float footprintDistance(HistoryFootprint fp) { return fp.surface < 0.0 ? kSky : dot(fp.w, fp.d); }

// The history's colour at `at`. Inside one surface, Catmull-Rom from five bilinear reads
// (the 4x4 filter with its corners dropped, each pair of middle taps folded into one
// bilinear read), clamped to the middle texels' range against the filter's ringing; at
// an edge, bilinear over the texels of the footprint's surface.
vec3 historyColour(vec2 at, HistoryFootprint fp) {
  ivec2 last = textureSize(uHistory, 0) - 1;
  // The footprint's four colours in three reads, one a channel (gather's order: lo + y,
  // lo + xy, lo + x, lo).
  vec2 quad = (vec2(fp.lo) + 1.0) / vec2(last + 1);
  vec4 r = textureGather(uHistory, quad, 0), g = textureGather(uHistory, quad, 1), b = textureGather(uHistory, quad, 2);
  vec3 c00 = vec3(r.w, g.w, b.w), c10 = vec3(r.z, g.z, b.z), c01 = vec3(r.x, g.x, b.x), c11 = vec3(r.y, g.y, b.y);
  vec3 bilinear = fp.w.x * c00 + fp.w.y * c10 + fp.w.z * c01 + fp.w.w * c11;
  if (min(min(fp.w.x, fp.w.y), min(fp.w.z, fp.w.w)) <= 0.0 && fp.w != vec4(1.0, 0.0, 0.0, 0.0)) return bilinear;
  vec2 size = vec2(last + 1);
  vec2 texel = at - 0.5;
  vec2 f = texel - floor(texel);
  vec2 w0 = f * (-0.5 + f * (1.0 - 0.5 * f)), w1 = 1.0 + f * f * (-2.5 + 1.5 * f);
  vec2 w2 = f * (0.5 + f * (2.0 - 1.5 * f)), w3 = f * f * (-0.5 + 0.5 * f);
  vec2 w12 = w1 + w2;
  vec2 centre = floor(texel) + 0.5;  // texel lo's centre, pixels
  vec2 at0 = (centre - 1.0) / size, at12 = (centre + w2 / w12) / size, at3 = (centre + 2.0) / size;
  vec3 sum = textureLod(uHistory, vec2(at12.x, at0.y), 0.0).rgb * (w12.x * w0.y) +
             textureLod(uHistory, vec2(at0.x, at12.y), 0.0).rgb * (w0.x * w12.y) +
             textureLod(uHistory, at12, 0.0).rgb * (w12.x * w12.y) +
             textureLod(uHistory, vec2(at3.x, at12.y), 0.0).rgb * (w3.x * w12.y) +
             textureLod(uHistory, vec2(at12.x, at3.y), 0.0).rgb * (w12.x * w3.y);
  float weights = w12.x * w0.y + w0.x * w12.y + w12.x * w12.y + w3.x * w12.y + w12.x * w3.y;
  return clamp(sum / weights, min(min(c00, c10), min(c01, c11)), max(max(c00, c10), max(c01, c11)));
}

// No integer division or modulo in this pass: llvmpipe does them lane by lane, and a few
// a pixel cost the pass about a tenth.
bool rowTraced(int row, int rows) {
  int k = row - uTracedRows.x;  // row and uTracedRows.x are in 0 .. rows - 1
  return (k < 0 ? k + rows : k) < uTracedRows.y;
}

// The traced row of uFresh nearest `row` (in 0 .. rows - 1): itself where it is traced.
// The rows left are contiguous (wrapping past the top), so one of the traced rows next
// to them lies above or below row without wrapping.
int nearestTracedRow(int row, int rows) {
  int k = row - uTracedRows.x;  // rows from the first traced one, up
  k = k < 0 ? k + rows : k;
  if (k < uTracedRows.y) return row;
  int up = row + (rows - k), down = row - (k - uTracedRows.y + 1);
  bool upOk = up < rows, downOk = down >= 0;
  return upOk && (!downOk || up - row < row - down) ? up : down;
}

// On llvmpipe the paths of this pass cost every pixel, whichever it takes: with an early
// return that every pixel took, writing zeros, the pass still took 7.9 ms at 640x360,
// where writing zeros alone took 0.5 ms (docs/benchmarks.md). So the paths share their
// reads where they can, and the result is picked at the end, instead of each path
// reading and returning its own.
void main() {
  ivec2 p = ivec2(gl_FragCoord.xy);
  ivec2 freshSize = textureSize(uFresh, 0);
  int rows = freshSize.y;
  // Exact in float: a quotient of small integers is never within rounding of the next one.
  int row = int(floor(float(p.y) / float(uBlock)));
  int band = min(int(floor(float(row) / float(uBandRows))), kReprojectBands - 1);
  // Selects, not an index: llvmpipe spills dynamically indexed arrays to memory.
  ivec2 offset = band == 0 ? uOffsets[0] : band == 1 ? uOffsets[1] : band == 2 ? uOffsets[2] : uOffsets[3];
  bool ownRowTraced = rowTraced(row, rows);
  bool fresh = ownRowTraced && p - ivec2(floor(vec2(p) / float(uBlock))) * uBlock == offset;
  vec2 centre = vec2(p) + 0.5;
  // The four fresh samples around p (at image pixels uBlock b + offset; base is p's own
  // where p is fresh): the spatial fallback and the depths to reproject by.
  ivec2 base = ivec2(floor(vec2(p - offset) / float(uBlock)));
  // Their records in two reads (the terrain's distance and the objects', each -1 for
  // none), clamped at the image's edges as the sampler clamps: the nearest surface each
  // fresh sample saw, metres along its ray, or the sky (negative).
  vec2 quad = (vec2(base) + 1.0) / vec2(freshSize);
  vec4 terrainT = textureGather(uFreshAux, quad, 0), objectT = textureGather(uFreshAux, quad, 3);
  vec4 objectFirst = vec4(greaterThanEqual(objectT, vec4(0.0))) *
                     max(vec4(lessThan(terrainT, vec4(0.0))), vec4(lessThan(objectT, terrainT)));
  vec4 d = mix(terrainT, objectT, greaterThan(objectFirst, vec4(0.5)));
  // Only the samples of traced rows count (gather's order: two of row base.y + 1, then two
  // of base.y, each clamped as the sampler clamps).
  float lowKnown = float(rowTraced(clamp(base.y, 0, rows - 1), rows));
  float highKnown = float(rowTraced(clamp(base.y + 1, 0, rows - 1), rows));
  vec4 known = vec4(highKnown, highKnown, lowKnown, lowKnown);
  vec3 rd = rayThrough(centre, uSize, uNowRight, uNowUp, uNowForward);
  vec2 thenSize = vec2(textureSize(uHistory, 0));
  // A pixel of a row left untraced takes its depths from the history's texels where its
  // direction was (exact for a turn; the refinement below carries them through a step),
  // and failing them it keeps the history's colour there, unchecked: the spatial fallback
  // would reach across the rows left to the nearest traced one.
  vec2 ownThen = vec2(-1.0);
  bool ownInside = imagePosition(rd, thenSize, uThenRight, uThenUp, uThenForward, ownThen) &&
                   all(greaterThanEqual(ownThen, vec2(0.0))) && all(lessThan(ownThen, thenSize));
  HistoryFootprint own = historyFootprint(clamp(ownThen, vec2(0.5), thenSize - 0.5));
  if (!ownRowTraced) {
    d = own.d;
    known = vec4(greaterThan(own.d, vec4(kUntraced * 0.75))) * float(ownInside);
  }
  bvec4 surface = bvec4(vec4(greaterThanEqual(d, vec4(0.0))) * known);
  bool anySky = any(bvec4(vec4(lessThan(d, vec4(0.0))) * known));
  vec4 ds = mix(vec4(kBig), d, surface);
  float nearest = min(min(ds.x, ds.y), min(ds.z, ds.w));
  vec4 df = mix(vec4(0.0), d, surface);
  float farthest = max(max(df.x, df.y), max(df.z, df.w));
  // The candidates: the nearest surface, and the farthest or the sky where the samples
  // differ (an edge); one where they agree.
  float first = nearest < kBig ? nearest : kSky, second = anySky ? kSky : farthest;
  int count = (nearest >= kBig || (!anySky && sameSurface(farthest, nearest))) ? 1 : 2;
  if (uHaveHistory == 0 || fresh || known == vec4(0.0)) count = 0;
  float chosen = kBig;  // the distance, metres now, of the surface taken (kBig: none)
  bool chosenSky = false;
  vec2 chosenAt = vec2(0.0);
  HistoryFootprint chosenFootprint = HistoryFootprint(ivec2(0), vec4(kSky), vec4(1.0, 0.0, 0.0, 0.0), kSky);
  for (int c = 0; c < count; ++c) {
    float d = c == 0 ? first : second;
    bool sky = d < 0.0;
    // Where the candidate's point was, then where the history's surface there meets this
    // pixel's ray: a fixed point on a smooth surface, so the neighbour's depth need only
    // be near this pixel's.
    vec3 q = sky ? rd : rd * d - uThenEye;
    vec2 then = vec2(-1.0);
    bool inside;
    HistoryFootprint fp;
    vec3 h = vec3(0.0);
    inside = imagePosition(q, thenSize, uThenRight, uThenUp, uThenForward, then);
    for (int refine = 0; refine < 2 && inside; ++refine) {
      inside = all(greaterThanEqual(then, vec2(0.0))) && all(lessThan(then, thenSize));
      if (!inside) break;
      fp = historyFootprint(then);
      if (sky || fp.surface < 0.0) break;
      h = rayThrough(then, thenSize, uThenRight, uThenUp, uThenForward) * footprintDistance(fp) + uThenEye;
      if (refine == 1) break;
      float along = dot(h, rd);
      vec2 moved;
      inside = along > 0.0 && imagePosition(rd * along - uThenEye, thenSize, uThenRight, uThenUp, uThenForward, moved);
      // Converged (the usual case: a smooth surface, a small motion): no second read.
      if (!inside || distance(moved, then) < 0.02) break;
      then = moved;
    }
    if (!inside || fp.surface < kUntraced * 0.75 || sky != (fp.surface < 0.0)) continue;
    float now = kBig * 0.5;  // the sky loses to any surface
    if (!sky) {
      // The history's surface point, back in this frame, must lie on this pixel's ray.
      vec2 back;
      if (!imagePosition(h, uSize, uNowRight, uNowUp, uNowForward, back) || distance(back, centre) > kTolerancePixels)
        continue;
      now = length(h);
    }
    if (now < chosen) {
      chosen = now;
      chosenSky = sky;
      chosenAt = then;
      chosenFootprint = fp;
    }
  }
  // Bilinear between the four fresh samples, by the sampler: fresh sample b lies at
  // image position uBlock b + offset + 0.5.
  // A bilinear read that would reach a row left untraced reads the nearest traced row
  // alone.
  vec2 at = (centre - vec2(offset) - 0.5) / float(uBlock) + 0.5;
  int atRow = clamp(int(floor(at.y)), 0, rows - 1);
  int lowRow = clamp(int(floor(at.y - 0.5)), 0, rows - 1), highRow = clamp(int(floor(at.y + 0.5)), 0, rows - 1);
  if (!rowTraced(lowRow, rows) || !rowTraced(highRow, rows)) at.y = float(nearestTracedRow(atRow, rows)) + 0.5;
  vec4 spatial = vec4(textureLod(uFresh, at / vec2(freshSize), 0.0).rgb, kUntraced);
  // A pixel of a row left untraced that found no history takes it, unchecked, where its
  // direction was (beyond the history's edge, its nearest texels: a turn's new strip,
  // stretched), by the same reads.
  bool unchecked = chosen >= kBig && !ownRowTraced;
  if (unchecked) {
    chosenAt = clamp(ownThen, vec2(0.5), thenSize - 0.5);
    chosenFootprint = own;
  }
  vec4 history = vec4(historyColour(chosenAt, chosenFootprint), unchecked ? kUntraced : chosenSky ? kSky : chosen);
  vec4 traced = vec4(texelFetch(uFresh, base, 0).rgb, d.w < 0.0 ? kSky : d.w);
  outColourDistance = fresh ? traced : chosen < kBig || unchecked ? history : spatial;
}
