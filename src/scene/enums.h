// The one name table of each enum in the scene format. The parser (JsonReader::
// enumeration), the scene writer (sceneToJson) and the viewer's widgets all read these,
// so a new value is added here and nowhere else; the tables' sizes are pinned to the
// shared ID counts (core/ids.h) where the shaders see the enum too.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "scene/json_reader.h"
#include "scene/scene.h"

namespace terra {

// EnumNames<E>::names[int(e)] is the scene format's word for e.
template <typename E>
struct EnumNames;

template <>
struct EnumNames<MarchMethod> {
  static constexpr std::array<const char*, 7> names = {
      "cone", "pom", "linear", "maxmip", "relaxed", "relaxed_binary", "auto"};
};
template <>
struct EnumNames<SkyType> {
  static constexpr std::array<const char*, 3> names = {"procedural", "gradient", "cubemap"};
};
template <>
struct EnumNames<Aov> {
  static constexpr std::array<const char*, kAovCount> names = {"z",  "n",      "p",      "steps",
                                                               "id", "albedo", "samples"};
};
template <>
struct EnumNames<ByteOrder> {
  static constexpr std::array<const char*, 2> names = {"little", "big"};
};
template <>
struct EnumNames<TerrainEdge> {
  static constexpr std::array<const char*, ids::kEdgeCount> names = {"void", "skirt", "clamp"};
};
template <>
struct EnumNames<ShadowMethod> {
  static constexpr std::array<const char*, 2> names = {"map", "ray"};
};
template <>
struct EnumNames<TreeKind> {
  static constexpr std::array<const char*, ids::kTreeKindCount> names = {"conifer", "broadleaf"};
};
template <>
struct EnumNames<ToneMap> {
  static constexpr std::array<const char*, ids::kToneMapCount> names = {"aces", "linear", "agx"};
};
template <>
struct EnumNames<SdfType> {
  static constexpr std::array<const char*, ids::kSdfTypeCount> names = {
      "sphere", "box",       "round_box", "torus",      "capsule",  "cylinder",
      "cone",   "hex_prism", "menger",    "mandelbulb", "mandelbox"};
};
template <>
struct EnumNames<SdfOp> {
  static constexpr std::array<const char*, ids::kOpCount> names = {
      "union", "subtract", "intersect", "smooth_union", "smooth_subtract", "smooth_intersect"};
};
template <>
struct EnumNames<MaterialType> {
  static constexpr std::array<const char*, ids::kMaterialTypeCount> names = {
      "diffuse", "metal", "emissive", "mirror", "glass"};
};
template <>
struct EnumNames<MaterialTexture> {
  static constexpr std::array<const char*, ids::kTextureCount> names = {"none", "rock", "grass",
                                                                        "snow"};
};
template <>
struct EnumNames<LightType> {
  static constexpr std::array<const char*, 2> names = {"point", "spot"};
};

template <typename E>
const char* enumName(E e) {
  return EnumNames<E>::names.at(size_t(e));
}

template <typename E>
std::vector<std::string> enumNames() {
  return {EnumNames<E>::names.begin(), EnumNames<E>::names.end()};
}

template <typename E>
std::optional<E> enumFromName(std::string_view name) {
  const auto& names = EnumNames<E>::names;
  for (size_t i = 0; i < names.size(); ++i)
    if (name == names[i]) return E(i);
  return std::nullopt;
}

// The names joined by '\0' and ending in "\0\0": Dear ImGui's Combo items.
template <typename E>
std::string enumComboItems() {
  std::string out;
  for (const char* n : EnumNames<E>::names) {
    out += n;
    out += '\0';
  }
  return out + '\0';
}

// Reads an enum-valued key: one of the table's words, the default's word when absent.
template <typename E>
E readEnum(JsonReader& r, const std::string& path, E def) {
  return *enumFromName<E>(r.choice(path, enumName(def), enumNames<E>()));
}

inline const char* methodName(MarchMethod m) {
  return enumName(m);
}

}  // namespace terra
