// The split-sum DFG term (Karis, "Real Shading in Unreal Engine 4", SIGGRAPH 2013
// course notes): for GGX with Smith visibility, the directional albedo of a specular
// lobe is F0 * A + B, tabulated over (n.v, perceptual roughness). Also the GGX
// importance-sampling helpers the prefilter shares with it.
#pragma once

#include <glm/glm.hpp>
#include <vector>

namespace terra {

// size x size entries, row r = roughness (r + 0.5) / size, column c = n.v (c + 0.5) / size.
std::vector<glm::vec2> computeDfgLut(int size, int samples);

glm::dvec2 hammersley(unsigned i, unsigned n);
// Half vector in tangent space (z = normal) for GGX with alpha = roughness^2.
glm::dvec3 importanceSampleGgx(glm::dvec2 xi, double roughness);

}  // namespace terra
