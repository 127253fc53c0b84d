// The include resolver: defines after #version, each file once, and #line numbers that
// map a driver's log back to file:line.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>

#include "core/error.h"
#include "render/features.h"
#include "gl/shader_source.h"
#include "test_util.h"

using namespace terra;

TEST(ShaderSource, IncludesDefinesAndLineMapping) {
  test::TempDir dir;
  std::filesystem::create_directories(dir.path() / "common");
  std::ofstream(dir.file("main.frag")) << "#version 450 core\n#include \"common/a.glsl\"\n#include "
                                          "\"common/a.glsl\"\nvoid main() {}\n";
  std::ofstream(dir.file("common/a.glsl")) << "// a\nfloat a() { return 1.0; }\n";
  ShaderSource s = resolveShader(dir.path().string(), "main.frag", {"HAS_FOG 1"});
  ASSERT_EQ(s.files.size(), 2u);
  EXPECT_EQ(s.files[1], "common/a.glsl");
  EXPECT_EQ(s.text,
            "#version 450 core\n#define HAS_FOG 1\n#line 2 0\n#line 100001 1\n// a\nfloat a() { "
            "return 1.0; }\n"
            "#line 3 0\n#line 4 0\nvoid main() {}\n");
  // Mesa reports the #line's line number against source string 0; a driver that keeps
  // the source string reports the same line number with it.
  EXPECT_EQ(mapShaderLog("0:100002(7): error: `b' undeclared\n", s),
            "common/a.glsl:2:7: error: `b' undeclared\n");
  EXPECT_EQ(mapShaderLog("1:100002(7): error: `b' undeclared\n", s),
            "common/a.glsl:2:7: error: `b' undeclared\n");
  EXPECT_EQ(mapShaderLog("0(4) : error C1008: bad\n", s), "main.frag:4: error C1008: bad\n");
  EXPECT_EQ(mapShaderLog("0:500003(1): error: past the files\n", s).substr(0, 10), "<source 5>");
}

TEST(ShaderSource, MissingIncludeIsAnInternalError) {
  test::TempDir dir;
  std::ofstream(dir.file("main.frag")) << "#version 450 core\n#include \"nope.glsl\"\n";
  EXPECT_THROW(resolveShader(dir.path().string(), "main.frag", {}), InternalError);
}

TEST(ShaderSource, ProjectShadersResolve) {
  ShaderSource s =
      resolveShader(shaderRoot(), "render/terrain.frag", featureDefines(kMethodCone | kFeatureFog));
  EXPECT_NE(s.text.find("#define METHOD_CONE 1"), std::string::npos);
  EXPECT_NE(s.text.find("#define HAS_FOG 1"), std::string::npos);
  EXPECT_EQ(s.text.find("HAS_SHADOWS 1"), std::string::npos);
  EXPECT_GE(s.files.size(), 6u);
}

TEST(Features, ObjectsCompileOnlyTheirShapes) {
  Scene s;
  for (SdfType t : {SdfType::Sphere, SdfType::Menger, SdfType::Sphere}) {
    SdfObjectDesc o;
    o.type = t;
    s.objects.push_back(o);
  }
  auto shapeDefines = [](FeatureMask m) {
    std::vector<std::string> out;
    for (const std::string& d : featureDefines(m))
      if (d.rfind("HAS_SDF_", 0) == 0) out.push_back(d);
    return out;
  };
  EXPECT_EQ(shapeDefines(featuresFor(s)),
            (std::vector<std::string>{"HAS_SDF_SPHERE 1", "HAS_SDF_MENGER 1"}));
  EXPECT_EQ(featuresFor(s) & kShapeFeatures,
            shapeFeature(SdfType::Sphere) | shapeFeature(SdfType::Menger));
  EXPECT_FALSE(featuresFor(s) & kFeatureRepetition);
  s.objects[1].repeatCount = {1, 1, 3};
  EXPECT_TRUE(featuresFor(s) & kFeatureRepetition);
  // The uber program holds every shape and repetition; with the objects compiled out,
  // none of them.
  s.render.uberShader = true;
  EXPECT_EQ(programFeatures(s) & kShapeFeatures, kShapeFeatures);
  const std::vector<std::string> uber = shapeDefines(programFeatures(s));
  EXPECT_EQ(uber.size(), size_t(ids::kSdfTypeCount));
  EXPECT_NE(std::find(uber.begin(), uber.end(), "HAS_SDF_HEX_PRISM 1"), uber.end());
  EXPECT_TRUE(programFeatures(s) & kFeatureRepetition);
  s.render.disabledFeatures = kFeatureSdf;
  EXPECT_EQ(programFeatures(s) & kObjectCodeFeatures, 0u);
  s.render.uberShader = false;
  EXPECT_EQ(featuresFor(s) & kObjectCodeFeatures, 0u);
  EXPECT_TRUE(shapeDefines(featuresFor(s)).empty());
}

TEST(Features, SceneSelectsOnlyWhatItUses) {
  Scene s;
  s.fog.densityPerMetre = 0.0;
  s.sun.shadows = false;
  s.render.method = MarchMethod::Pom;
  FeatureMask m = featuresFor(s);
  EXPECT_FALSE(m & kFeatureFog);
  EXPECT_FALSE(m & kFeatureShadows);
  EXPECT_TRUE(m & kMethodPom);
  EXPECT_FALSE(m & kMethodCone);
  s.fog.densityPerMetre = 1e-4;
  EXPECT_TRUE(featuresFor(s) & kFeatureFog);
}
