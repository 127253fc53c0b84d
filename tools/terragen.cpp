// terramarch-terragen: the project's own heightmap generator.
// Gradient noise (Perlin 2002, "Improving Noise") summed as fBm and as a ridged
// multifractal (Musgrave, "Texturing & Modeling", ch. 16), domain-warped (Quilez,
// "Domain warping"), then thermal erosion (Musgrave, Kolb & Mace 1989) to form talus
// slopes. The eroded style damps each octave by the slope of those before it (Quilez,
// "Elevated", 2009) and carves the result with water droplets that erode where they run
// fast and deposit where they slow (Beyer 2015, "Implementation of a method for
// hydraulic erosion"; after Mei, Decaudin & Hu 2007). Writes a 16-bit greyscale PNG.
#include <algorithm>
#include <random>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "core/error.h"
#include "core/image_io.h"
#include "core/tonemap.h"
#include "terrain/erosion.h"

using namespace terra;

namespace {

struct Noise {
  std::vector<int> perm;
  int period = 256;  // lattice cells after which the noise repeats (must divide 256)
  explicit Noise(uint32_t seed) : perm(512) {
    std::vector<int> p(256);
    for (int i = 0; i < 256; ++i) p[size_t(i)] = i;
    uint32_t s = seed * 2654435761u + 1u;
    for (int i = 255; i > 0; --i) {
      s = s * 1664525u + 1013904223u;
      std::swap(p[size_t(i)], p[size_t(s % uint32_t(i + 1))]);
    }
    for (int i = 0; i < 512; ++i) perm[size_t(i)] = p[size_t(i & 255)];
  }
  static double fade(double t) { return t * t * t * (t * (t * 6 - 15) + 10); }
  double grad(int h, double x, double y) const {
    static const double g[8][2] = {{1, 0},
                                   {-1, 0},
                                   {0, 1},
                                   {0, -1},
                                   {0.7071, 0.7071},
                                   {-0.7071, 0.7071},
                                   {0.7071, -0.7071},
                                   {-0.7071, -0.7071}};
    return g[h & 7][0] * x + g[h & 7][1] * y;
  }
  // Gradient noise in about [-1, 1], repeating every period lattice cells. (The lattice
  // once wrapped at 256 whatever the period: the material textures were not tileable,
  // and every tile's border showed on the ground as a seam.)
  double operator()(double x, double y) const {
    int xi = int(std::floor(x)), yi = int(std::floor(y));
    double xf = x - xi, yf = y - yi;
    auto wrap = [&](int i) { return size_t(((i % period) + period) % period); };
    const size_t i0 = wrap(xi), i1 = wrap(xi + 1), j0 = wrap(yi), j1 = wrap(yi + 1);
    int aa = perm[size_t(perm[i0]) + j0], ab = perm[size_t(perm[i0]) + j1];
    int ba = perm[size_t(perm[i1]) + j0], bb = perm[size_t(perm[i1]) + j1];
    double u = fade(xf), v = fade(yf);
    double x1 = std::lerp(grad(aa, xf, yf), grad(ba, xf - 1, yf), u);
    double x2 = std::lerp(grad(ab, xf, yf - 1), grad(bb, xf - 1, yf - 1), u);
    return std::lerp(x1, x2, v) * 1.41;
  }
};

double fbm(const Noise& n, double x, double y, int octaves, double gain = 0.5) {
  double sum = 0, amp = 1, norm = 0;
  for (int i = 0; i < octaves; ++i) {
    sum += amp * n(x, y);
    norm += amp;
    amp *= gain;
    x = x * 2.03 + 17.1;
    y = y * 2.03 - 9.7;
  }
  return sum / norm;
}

// Ridged multifractal: sharp crests where the noise crosses zero, each octave
// weighted by the one before so that detail gathers on the ridges.
double ridged(const Noise& n, double x, double y, int octaves) {
  double sum = 0, amp = 0.5, weight = 1, norm = 0;
  for (int i = 0; i < octaves; ++i) {
    double r = 1.0 - std::abs(n(x, y));
    r *= r;
    r *= weight;
    weight = std::clamp(r * 2.0, 0.0, 1.0);
    sum += r * amp;
    norm += amp;
    amp *= 0.5;
    x = x * 2.01 + 31.7;
    y = y * 2.01 + 5.3;
  }
  return sum / norm;
}

// Tileable fBm over [0, period)^2: octaves double the frequency and the period together,
// and shift by whole lattice cells, so every octave repeats on the tile.
double tileFbm(Noise& n, double x, double y, int basePeriod, int octaves, double gain = 0.5) {
  double sum = 0, amp = 1, norm = 0;
  for (int i = 0; i < octaves; ++i) {
    const int scale = 1 << i;
    n.period = basePeriod * scale;
    sum += amp * n(x * scale + 17 * i, y * scale + 31 * i);
    norm += amp;
    amp *= gain;
  }
  n.period = 256;
  return sum / norm;
}

// Material albedo textures (sRGB PNG), tileable, for triplanar use on the terrain.
Image materialTexture(const std::string& kind, int size, uint32_t seed) {
  Noise a(seed), b(seed + 7), c(seed + 13);
  Image img = makeImage(size, size, 3);
  const int P = 8;  // lattice cells across the tile at the lowest octave
  for (int y = 0; y < size; ++y)
    for (int x = 0; x < size; ++x) {
      const double u = double(x) / size * P, v = double(y) / size * P;
      double r, g, bl;
      const double base = tileFbm(a, u, v, P, 6);
      const double detail = tileFbm(b, u * 4, v * 4, P * 4, 3);
      if (kind == "rock") {
        // Layered stone with darker cracks along the zero set of a second noise.
        double crack =
            1.0 - std::exp(-std::pow(std::abs(tileFbm(c, u * 2, v * 2, P * 2, 4)) * 9.0, 2.0));
        double t = 0.5 + 0.35 * base + 0.15 * detail;
        r = 0.20 + 0.14 * t;
        g = 0.17 + 0.12 * t;
        bl = 0.14 + 0.10 * t;
        double k = 0.55 + 0.45 * crack;
        r *= k;
        g *= k;
        bl *= k;
      } else if (kind == "grass") {
        double dry =
            std::clamp(0.5 + 1.2 * tileFbm(c, u * 0.5 + 3, v * 0.5 + 5, P / 2, 3), 0.0, 1.0);
        double t = 0.5 + 0.3 * base + 0.35 * detail;
        r = (0.07 + 0.10 * dry) * (0.7 + 0.6 * t);
        g = (0.15 + 0.05 * dry) * (0.7 + 0.6 * t);
        bl = (0.03 + 0.03 * dry) * (0.7 + 0.6 * t);
      } else {  // snow
        double t = 0.5 + 0.25 * base + 0.1 * detail;
        r = 0.78 + 0.12 * t;
        g = 0.82 + 0.11 * t;
        bl = 0.88 + 0.08 * t;
      }
      img.at(x, y, 0) = float(srgbEncode(float(r)));
      img.at(x, y, 1) = float(srgbEncode(float(g)));
      img.at(x, y, 2) = float(srgbEncode(float(bl)));
    }
  return img;
}

// Maps built to break marchers, with values 0..1 (no erosion, no normalisation):
// walls: blocks 150 samples wide, each 0 or 1 by the seed (sheer walls of the full
// range); noise: white noise at the sample rate; needles: one-sample spikes on a 97 x 89
// lattice, else 0; terraces: 8 steps of 40 samples along the diagonal.
bool adversarialStyle(const std::string& style) {
  return style == "walls" || style == "noise" || style == "needles" || style == "terraces";
}

Image adversarialMap(const std::string& style, int width, int height, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  const int blocksX = width / 150 + 1, blocksZ = height / 150 + 1;
  std::vector<float> blocks(size_t(blocksX) * blocksZ);
  for (float& b : blocks) b = u(rng) < 0.5f ? 1.0f : 0.0f;
  Image img = makeImage(width, height, 1);
  for (int z = 0; z < height; ++z)
    for (int x = 0; x < width; ++x) {
      float v = 0.0f;
      if (style == "walls")
        v = blocks[size_t(z / 150) * blocksX + x / 150];
      else if (style == "noise")
        v = u(rng);
      else if (style == "needles")
        v = (x % 97 == 0 && z % 89 == 0) ? 1.0f : 0.0f;
      else
        v = float(((x + z) / 40) % 8) / 7.0f;
      img.pixels[size_t(z) * width + x] = v;
    }
  return img;
}

// Maps the grid's heights linearly onto 0..1 (a flat grid onto 0).
void normaliseToUnit(HeightGrid& grid) {
  auto [mn, mx] = std::minmax_element(grid.values.begin(), grid.values.end());
  const double lo = *mn, span = std::max(*mx - *mn, 1e-12);
  for (double& v : grid.values) v = (v - lo) / span;
}

Image imageOf(const HeightGrid& grid) {
  Image img = makeImage(grid.width, grid.height, 1);
  for (size_t i = 0; i < grid.values.size(); ++i) img.pixels[i] = float(grid.values[i]);
  return img;
}

// The alpine and hills styles: warped fBm ranges, thermally eroded, normalised to 0..1.
Image landscapeMap(const std::string& style, int width, int height, uint32_t seed) {
  Noise noise(seed), warpNoise(seed + 101);
  HeightGrid grid{width, height, std::vector<double>(size_t(width) * height)};
  std::vector<double>& h = grid.values;
  const double scale = 4.0 / double(std::max(width, height));
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      double px = x * scale, py = y * scale;
      double wx = px + 0.6 * fbm(warpNoise, px * 0.7, py * 0.7, 4);
      double wy = py + 0.6 * fbm(warpNoise, px * 0.7 + 5.2, py * 0.7 + 1.3, 4);
      double v;
      if (style == "alpine") {
        double ranges = ridged(noise, wx * 0.9, wy * 0.9, 9);
        double base = 0.5 + 0.5 * fbm(noise, wx * 0.35 + 11.0, wy * 0.35 - 4.0, 5);
        v = std::pow(ranges, 1.6) * (0.45 + 0.75 * base) + 0.08 * base;
      } else {
        double rolling = 0.5 + 0.5 * fbm(noise, wx * 0.8, wy * 0.8, 8, 0.47);
        double valleys = 1.0 - std::abs(fbm(noise, wx * 0.3 + 3.0, wy * 0.3 + 7.0, 3));
        v = rolling * (0.35 + 0.65 * std::pow(valleys, 3.0));
      }
      h[size_t(y) * width + x] = v;
    }
  normaliseToUnit(grid);
  // Talus angle in normalised units per sample: about 35 degrees for a 600 m range
  // over 1025 samples of 4 m.
  erodeByTalus(grid, style == "alpine" ? 40 : 20, 4.0 / double(width), 0.5);
  normaliseToUnit(grid);
  return imageOf(grid);
}

// fBm whose octaves fade where the octaves before them are steep (Quilez's "Elevated"):
// slopes stay smooth and detail gathers on flats and crests, as erosion leaves it. The
// derivative of each octave is taken by central differences (eps in lattice units).
double dampedFbm(const Noise& n, double x, double y, int octaves) {
  double sum = 0, amp = 1, norm = 0, dx = 0, dy = 0;
  const double eps = 1e-3;
  for (int i = 0; i < octaves; ++i) {
    const double v = n(x, y);
    dx += (n(x + eps, y) - n(x - eps, y)) / (2 * eps) * amp;
    dy += (n(x, y + eps) - n(x, y - eps)) / (2 * eps) * amp;
    sum += amp * v / (1.0 + dx * dx + dy * dy);
    norm += amp;
    amp *= 0.5;
    // Rotate between octaves (about 37 degrees) so that lattice axes do not line up.
    const double rx = 1.6 * x - 1.2 * y, ry = 1.2 * x + 1.6 * y;
    x = rx + 13.7;
    y = ry - 7.1;
  }
  return sum / norm;
}

// The eroded style: broad ranges (a ridged multifractal) under slope-damped fBm, then
// one droplet per sample of hydraulic erosion, a little thermal erosion for talus, and
// one binomial pass for the roughness the droplets leave (erosion.h smoothBinomial).
Image erodedMap(int width, int height, uint32_t seed, double reliefSamples) {
  Noise noise(seed), warpNoise(seed + 101), detailNoise(seed + 57);
  HeightGrid grid{width, height, std::vector<double>(size_t(width) * height)};
  std::vector<double>& h = grid.values;
  const double scale = 4.0 / double(std::max(width, height));
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      const double px = x * scale, py = y * scale;
      const double wx = px + 0.4 * fbm(warpNoise, px * 0.6, py * 0.6, 4);
      const double wy = py + 0.4 * fbm(warpNoise, px * 0.6 + 5.2, py * 0.6 + 1.3, 4);
      const double ranges = ridged(noise, wx * 0.45, wy * 0.45, 5);
      const double detail = 0.5 + 0.5 * dampedFbm(detailNoise, wx * 1.2, wy * 1.2, 10);
      // ranges^1.5 by a square root, not std::pow: the droplets below are chaotic (one
      // sample changed in its last bit moves 90% of the map by a metre on average), and
      // libm's pow may round differently on another CPU, where sqrt is exact everywhere.
      // Nothing in this style calls a transcendental function, so a seed gives the same
      // map on any x86-64 machine that builds it.
      const double sharpened = ranges * std::sqrt(ranges);
      h[size_t(y) * width + x] = sharpened * 0.75 + detail * 0.35 * (0.3 + ranges);
    }
  normaliseToUnit(grid);
  WaterErosionParams water;
  water.droplets = width * height;
  water.seed = seed;
  water.reliefSamples = reliefSamples;
  erodeByWater(grid, water);
  // Talus of 1.2 samples of height per sample (50 degrees): water's sharpest cuts slump.
  erodeByTalus(grid, 8, 1.2 / reliefSamples, 0.5);
  smoothBinomial(grid, 1);
  normaliseToUnit(grid);
  return imageOf(grid);
}

int usage(std::FILE* out = stderr, int status = kExitInput) {
  std::fprintf(
      out,
      "Generates heightmaps (16-bit PNG) and tileable material textures for terramarch.\n"
      "usage: terramarch-terragen -o OUT.png [--size N] [--height M] [--seed S] [--style "
      "alpine|hills|eroded|walls|noise|needles|terraces]\n"
      "  --size N     samples along x (default 1025)\n"
      "  --height M   samples along z (default = size)\n"
      "  --style      alpine: ridged ranges with eroded talus; hills: rolling fBm with valleys;\n"
      "               eroded: ranges carved by water (gullies, filled valleys), about 6 s at 1025\n"
      "               walls, noise, needles, terraces: adversarial maps for the march's tests\n"
      "  --material   rock|grass|snow: a tileable sRGB albedo texture instead (--size square)\n"
      "  --help, --version\n");
  return status;
}

}  // namespace

int main(int argc, char** argv) {
  std::string out, style = "alpine", material;
  int width = 1025, height = -1;
  uint32_t seed = 1;
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    if (a == "--help" || a == "-h") return usage(stdout, kExitOk);
    if (a == "--version") {
      std::printf("terramarch-terragen %s\n", TERRAMARCH_VERSION);
      return kExitOk;
    }
    auto next = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "terramarch-terragen: %s: option needs a value\n", a.c_str());
        std::exit(kExitInput);
      }
      return argv[++i];
    };
    try {
      if (a == "-o")
        out = next();
      else if (a == "--size")
        width = std::stoi(next());
      else if (a == "--height")
        height = std::stoi(next());
      else if (a == "--seed")
        seed = uint32_t(std::stoul(next()));
      else if (a == "--style")
        style = next();
      else if (a == "--material")
        material = next();
      else
        return usage();
    } catch (const std::exception&) {
      std::fprintf(stderr, "terramarch-terragen: %s: expected a number\n", a.c_str());
      return kExitInput;
    }
  }
  if (height < 0) height = width;
  if (!material.empty()) {
    if (material != "rock" && material != "grass" && material != "snow") return usage();
    try {
      writePng8(out, materialTexture(material, width, seed));
    } catch (const InputError& e) {
      std::fprintf(stderr, "terramarch-terragen: %s\n", e.what());
      return kExitInput;
    }
    std::printf("terramarch-terragen: wrote %s (%dx%d %s texture, seed %u)\n", out.c_str(), width,
                width, material.c_str(), seed);
    return kExitOk;
  }
  if (out.empty() || width < 2 || height < 2 || width > 16384 || height > 16384 ||
      (style != "alpine" && style != "hills" && style != "eroded" && !adversarialStyle(style)))
    return usage();

  // The eroded style's relief: its range spans this many samples of height (the alpine
  // scenes: 800 m over 1025 samples of 4 m, 200), which sets how steep water sees it.
  const double reliefSamples = 200.0 * double(std::max(width, height)) / 1025.0;
  const Image img = adversarialStyle(style) ? adversarialMap(style, width, height, seed)
                    : style == "eroded"     ? erodedMap(width, height, seed, reliefSamples)
                                            : landscapeMap(style, width, height, seed);
  try {
    if (imageExtension(out) != "png") throw InputError(out, "terragen writes .png (16-bit)");
    writePng16(out, img);
  } catch (const InputError& e) {
    std::fprintf(stderr, "terramarch-terragen: %s\n", e.what());
    return kExitInput;
  }
  std::printf("terramarch-terragen: wrote %s (%dx%d, style %s, seed %u)\n", out.c_str(), width,
              height, style.c_str(), seed);
  return kExitOk;
}
