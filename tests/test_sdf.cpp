// The SDF library on the CPU: known distances at chosen points, exactness (|grad d| = 1
// and d equal to the distance to the nearest surface point found by brute force), and
// the smooth operators' bounds.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <random>

#include "sdf/sdf.h"

using namespace terra;
using glm::dvec2;
using glm::dvec3;

namespace {

using Sdf = std::function<double(const dvec3&)>;

struct Primitive {
  const char* name;
  Sdf f;
  double extent;  // a radius that contains the shape
};

std::vector<Primitive> primitives() {
  return {
      {"sphere", [](const dvec3& p) { return sdf::sdSphere(p, 1.5); }, 1.5},
      {"box",
       [](const dvec3& p) {
         return sdf::sdBox(p, {1.0, 0.5, 2.0});
       },
       2.3},
      {"round_box",
       [](const dvec3& p) {
         return sdf::sdRoundBox(p, {1.0, 0.5, 2.0}, 0.2);
       },
       2.3},
      {"torus",
       [](const dvec3& p) {
         return sdf::sdTorus(p, {2.0, 0.5});
       },
       2.5},
      {"capsule", [](const dvec3& p) { return sdf::sdCapsule(p, 1.0, 0.5); }, 1.5},
      {"cylinder", [](const dvec3& p) { return sdf::sdCylinder(p, 1.0, 0.7); }, 1.3},
      {"cone", [](const dvec3& p) { return sdf::sdCappedCone(p, 1.0, 1.0, 0.2); }, 1.5},
      {"hex_prism",
       [](const dvec3& p) {
         return sdf::sdHexPrism(p, {1.0, 1.5});
       },
       2.0},
  };
}

}  // namespace

TEST(Sdf, KnownDistancesAtChosenPoints) {
  EXPECT_DOUBLE_EQ(sdf::sdSphere({3, 0, 4}, 1.0), 4.0);
  EXPECT_DOUBLE_EQ(sdf::sdBox({3, 0, 0}, {1, 1, 1}), 2.0);
  EXPECT_DOUBLE_EQ(sdf::sdBox({0, 0, 0}, {1, 2, 3}), -1.0);
  EXPECT_NEAR(sdf::sdBox({2, 2, 0}, {1, 1, 1}), std::sqrt(2.0), 1e-15);  // nearest an edge
  EXPECT_NEAR(sdf::sdRoundBox({2, 2, 0}, {1, 1, 1}, 0.25), std::hypot(1.25, 1.25) - 0.25, 1e-15);
  EXPECT_DOUBLE_EQ(sdf::sdTorus({2, 0, 0}, {2, 0.5}), -0.5);   // inside the tube's core
  EXPECT_DOUBLE_EQ(sdf::sdTorus({0, 0, 0}, {2, 0.5}), 1.5);    // the hole's centre
  EXPECT_DOUBLE_EQ(sdf::sdCapsule({0, 3, 0}, 1.0, 0.5), 1.5);  // above the top cap
  EXPECT_DOUBLE_EQ(sdf::sdCapsule({2, 0.5, 0}, 1.0, 0.5), 1.5);
  EXPECT_DOUBLE_EQ(sdf::sdCylinder({0, 3, 0}, 1.0, 0.7), 2.0);
  EXPECT_NEAR(sdf::sdCylinder({1.7, 2, 0}, 1.0, 0.7), std::sqrt(2.0), 1e-15);  // nearest the rim
  EXPECT_DOUBLE_EQ(sdf::sdCappedCone({0, 3, 0}, 1.0, 1.0, 0.2), 2.0);          // above the top disc
  EXPECT_DOUBLE_EQ(sdf::sdCappedCone({0, -4, 0}, 1.0, 1.0, 0.2), 3.0);         // below the base
  EXPECT_DOUBLE_EQ(sdf::sdHexPrism({0, 3, 0}, {1.0, 1.5}), 2.0);               // off a flat side
  EXPECT_DOUBLE_EQ(sdf::sdHexPrism({0, 0, 4}, {1.0, 1.5}), 2.5);               // off an end
  // A hexagon's vertex sits at apothem / cos(30 degrees) along x.
  EXPECT_NEAR(sdf::sdHexPrism({1.0 / std::cos(M_PI / 6) + 1.0, 0, 0}, {1.0, 1.5}), 1.0, 1e-12);
}

TEST(Sdf, EveryPrimitiveIsExact) {
  // Exactness, checked two ways at random points outside: the gradient has unit length,
  // and d equals the distance to the nearest point of a dense sample of the surface
  // (surface points found by projecting random points along the gradient).
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (const Primitive& prim : primitives()) {
    auto grad = [&](const dvec3& p) {
      const double e = 1e-6;
      return dvec3(prim.f(p + dvec3(e, 0, 0)) - prim.f(p - dvec3(e, 0, 0)),
                   prim.f(p + dvec3(0, e, 0)) - prim.f(p - dvec3(0, e, 0)),
                   prim.f(p + dvec3(0, 0, e)) - prim.f(p - dvec3(0, 0, e))) /
             (2 * e);
    };
    std::vector<dvec3> surface;
    for (int i = 0; i < 40000; ++i) {
      dvec3 p(u(rng) * prim.extent * 1.3, u(rng) * prim.extent * 1.3, u(rng) * prim.extent * 1.3);
      for (int k = 0; k < 4; ++k) p -= grad(p) * prim.f(p);  // exact SDF: one step lands
      if (std::abs(prim.f(p)) < 1e-9) surface.push_back(p);
    }
    ASSERT_GT(surface.size(), 20000u) << prim.name;
    int checked = 0;
    for (int i = 0; i < 300; ++i) {
      dvec3 p(u(rng) * prim.extent * 2, u(rng) * prim.extent * 2, u(rng) * prim.extent * 2);
      const double d = prim.f(p);
      if (d < 0.05) continue;
      const dvec3 g = grad(p);
      EXPECT_NEAR(glm::length(g), 1.0, 1e-5) << prim.name;
      double nearest = 1e30;
      for (const dvec3& s : surface) nearest = std::min(nearest, glm::length(p - s));
      // The sample is dense but finite: the true distance is at most the nearest sample.
      EXPECT_LE(d, nearest + 1e-9) << prim.name;
      EXPECT_GE(d, nearest - 0.05) << prim.name;
      ++checked;
    }
    EXPECT_GT(checked, 100) << prim.name;
  }
}

TEST(Sdf, SmoothOperatorsStayWithinAQuarterOfTheBlend) {
  std::mt19937 rng(6);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  for (int i = 0; i < 10000; ++i) {
    double a = u(rng), b = u(rng), k = std::abs(u(rng)) * 0.5;
    const double su = sdf::opSmoothUnion(a, b, k);
    EXPECT_LE(su, sdf::opUnion(a, b) + 1e-15);
    EXPECT_GE(su, sdf::opUnion(a, b) - k / 4 - 1e-15);
    const double si = sdf::opSmoothIntersect(a, b, k);
    EXPECT_GE(si, sdf::opIntersect(a, b) - 1e-15);
    EXPECT_LE(si, sdf::opIntersect(a, b) + k / 4 + 1e-15);
    const double ss = sdf::opSmoothSubtract(a, b, k);
    EXPECT_GE(ss, sdf::opSubtract(a, b) - 1e-15);
    EXPECT_LE(ss, sdf::opSubtract(a, b) + k / 4 + 1e-15);
    // Far from each other the smooth and hard results agree exactly.
    if (std::abs(a - b) >= k) EXPECT_DOUBLE_EQ(su, std::min(a, b));
  }
}

TEST(Sdf, FractalEstimatesAreLipschitzAndNeverOverstep) {
  // A distance estimate is safe for sphere tracing when it never exceeds the distance
  // to the set: checked against interior points found on a grid, from 400 points
  // outside. (The escape-time estimates of the Mandelbulb and Mandelbox are not
  // 1-Lipschitz where the iteration count at bailout changes; the Menger sponge's is,
  // and that is checked too.)
  struct Fractal {
    const char* name;
    Sdf f;
    double extent;
  };
  const std::vector<Fractal> fractals = {
      {"menger", [](const dvec3& p) { return sdf::sdMenger(p, 4); }, 1.1},
      {"mandelbulb", [](const dvec3& p) { return sdf::sdMandelbulb(p, 10); }, 1.3},
      {"mandelbox", [](const dvec3& p) { return sdf::sdMandelbox(p, 12); }, 6.5},
  };
  std::mt19937 rng(8);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (const Fractal& fr : fractals) {
    // Interior points on a grid.
    std::vector<dvec3> inside;
    const int n = 40;
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j)
        for (int k = 0; k < n; ++k) {
          dvec3 p = (dvec3(i, j, k) / double(n - 1) * 2.0 - 1.0) * fr.extent;
          if (fr.f(p) < 0.0) inside.push_back(p);
        }
    ASSERT_GT(inside.size(), 50u) << fr.name;
    int checked = 0;
    for (int i = 0; i < 600; ++i) {
      dvec3 p(u(rng), u(rng), u(rng));
      // Near the set, and a third of them far off (where an escape-time estimate grows
      // like r log r).
      p *= fr.extent * (i % 3 == 0 ? 6.0 : 1.6);
      const double d = fr.f(p);
      if (d <= 0.0) continue;
      double nearest = 1e30;
      for (const dvec3& q : inside) nearest = std::min(nearest, glm::length(p - q));
      EXPECT_LE(d, nearest + 1e-9)
          << fr.name << " oversteps at " << p.x << "," << p.y << "," << p.z;
      ++checked;
    }
    EXPECT_GT(checked, 100) << fr.name;
  }
  // Far away the sponge is a cube; and its estimate is 1-Lipschitz everywhere.
  EXPECT_NEAR(sdf::sdMenger({5, 0, 0}, 4), 4.0, 1e-12);
  for (int i = 0; i < 20000; ++i) {
    dvec3 p(u(rng) * 1.5, u(rng) * 1.5, u(rng) * 1.5),
        step(u(rng) * 1e-3, u(rng) * 1e-3, u(rng) * 1e-3);
    ASSERT_LE(std::abs(sdf::sdMenger(p + step, 4) - sdf::sdMenger(p, 4)),
              glm::length(step) * (1 + 1e-9));
  }
}

TEST(Sdf, TheMandelbulbsTrigFreePowerIsTheSphericalFormula) {
  // sdMandelbulb raises z to the 8th power by complex squarings of its angles. Here the
  // textbook form (White & Nylander: theta = acos(z / r), phi = atan(y, x), both times
  // 8) runs beside it, in double, and the two estimates must agree wherever the
  // iteration has not become chaotic (a few iterations, where rounding cannot grow into
  // a different orbit), on and off the polar axis.
  auto spherical = [](dvec3 p, int iterations) {
    double rp = glm::length(p);
    if (rp > 2.0) return rp - 1.25;
    dvec3 z = p;
    double dr = 1.0, r = 0.0;
    for (int i = 0; i < iterations; ++i) {
      r = glm::length(z);
      if (r > 2.0) break;
      const double theta = 8.0 * std::acos(std::clamp(z.z / std::max(r, 1e-12), -1.0, 1.0));
      const double phi = 8.0 * std::atan2(z.y, z.x);
      dr = 8.0 * std::pow(r, 7.0) * dr + 1.0;
      z = std::pow(r, 8.0) * dvec3(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi),
                                   std::cos(theta)) +
          p;
    }
    r = std::max(r, 1e-12);
    return 0.5 * std::log(r) * r / dr;
  };
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.3, 1.3);
  std::vector<dvec3> points = {{0, 0, 0.5}, {0, 0, -0.9}, {0, 0, 1.1}, {1e-9, 0, 0.7}, {0.3, 0, 0}};
  for (int i = 0; i < 2000; ++i) points.emplace_back(u(rng), u(rng), u(rng));
  int inside = 0;
  for (const dvec3& p : points)
    for (int iterations : {1, 2, 3}) {
      const double want = spherical(p, iterations), got = sdf::sdMandelbulb(p, iterations);
      ASSERT_NEAR(got, want, 1e-9 * (1.0 + std::abs(want)))
          << "at " << p.x << "," << p.y << "," << p.z << ", " << iterations << " iterations";
      inside += iterations == 3 && want < 0.0;
    }
  EXPECT_GT(inside, 20);  // the points reach the set, not only the far-off bound
}

// --- Scenes of objects (src/sdf/sdf_scene.h): repetition, groups, bounds.

#include "scene/scene.h"
#include "sdf/sdf_scene.h"

namespace {

SdfObjectDesc makeObject(SdfType type, dvec3 position, SdfOp op = SdfOp::Union) {
  SdfObjectDesc o;
  o.type = type;
  o.position = position;
  o.op = op;
  return o;
}

}  // namespace

TEST(SdfScene, RepetitionEqualsTheNearestOfAllCopiesAndNeverExceedsIt) {
  // A rotated box repeated 4 x 1 x 3: the evaluated distance (nearest cell and its
  // neighbours) must equal the exact minimum over all twelve copies wherever that
  // minimum is below half a spacing, and never exceed it anywhere.
  SdfObjectDesc o = makeObject(SdfType::Box, {3.0, 1.0, -2.0});
  o.size = {1.2, 2.0, 0.8};
  o.rotationDeg = {30.0, 0.0, 0.0};
  o.repeatCount = {4, 1, 3};
  o.repeatSpacingMetres = {2.5, 0.0, 2.0};
  const dvec3 extent = objectExtentMetres(o);
  ASSERT_LT(2.0 * extent.x, o.repeatSpacingMetres.x);
  ASSERT_LT(2.0 * extent.z, o.repeatSpacingMetres.z);
  SdfObjectDesc single = o;
  single.repeatCount = {1, 1, 1};
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-8.0, 8.0);
  double worstBelow = 0.0;
  for (int i = 0; i < 20000; ++i) {
    const dvec3 p = o.position + dvec3(u(rng), u(rng) * 0.5, u(rng));
    double exact = 1e30;
    for (int ix = 0; ix < 4; ++ix)
      for (int iz = 0; iz < 3; ++iz) {
        single.position = o.position + dvec3((ix - 1.5) * 2.5, 0.0, (iz - 1.0) * 2.0);
        exact = std::min(exact, objectDistance(single, p));
      }
    const double d = objectDistance(o, p);
    ASSERT_LE(d, exact + 1e-9) << "oversteps at " << p.x << "," << p.y << "," << p.z;
    if (exact < 1.0) worstBelow = std::max(worstBelow, std::abs(d - exact));
  }
  EXPECT_LT(worstBelow, 1e-9);
  // Away from the grid the bound on the copies not evaluated tends to the true distance:
  // a penumbra estimate reads any shortfall as shadow. (A constant half spacing, 1 m
  // here, was the bound before, and darkened the light passing over such grids.)
  for (double above : {3.0, 10.0, 40.0}) {
    const dvec3 p = o.position + dvec3(0.7, above, -0.3);
    double exact = 1e30;
    for (int ix = 0; ix < 4; ++ix)
      for (int iz = 0; iz < 3; ++iz) {
        single.position = o.position + dvec3((ix - 1.5) * 2.5, 0.0, (iz - 1.0) * 2.0);
        exact = std::min(exact, objectDistance(single, p));
      }
    EXPECT_GE(objectDistance(o, p), 0.95 * exact) << above << " m above the grid";
  }
  // Every copy lies within the object's bounding sphere.
  EXPECT_GE(objectBoundRadius(o), glm::length(dvec3(1.5 * 2.5, 0.0, 2.0)) + 1.0);
}

TEST(SdfScene, AnOperatorActsOnItsOwnGroupOnly) {
  // Group 0: a box with a sphere subtracted; group 1: a sphere the subtraction overlaps.
  SdfObjectDesc box = makeObject(SdfType::Box, {0.0, 0.0, 0.0});
  box.size = {2.0, 2.0, 2.0};
  SdfObjectDesc bite = makeObject(SdfType::Sphere, {1.0, 0.0, 0.0}, SdfOp::Subtract);
  bite.radiusMetres = 0.8;
  SdfObjectDesc other = makeObject(SdfType::Sphere, {1.6, 0.0, 0.0});
  other.radiusMetres = 0.5;
  const std::vector<SdfObjectDesc> objects = {box, bite, other};
  const std::vector<SdfGroup> groups = sdfGroups(objects);
  ASSERT_EQ(groups.size(), 2u);
  EXPECT_EQ(groups[0].first, 0);
  EXPECT_EQ(groups[0].end, 2);
  EXPECT_EQ(groups[1].first, 2);
  // Inside the bite, outside the other sphere: empty.
  EXPECT_GT(sceneDistance(objects, {0.5, 0.0, 0.0}), 0.0);
  // Inside the other sphere, and inside the bite: the bite does not carve it.
  EXPECT_NEAR(sceneDistance(objects, {1.4, 0.0, 0.0}), -0.3, 1e-12);
  // Inside the box, away from the bite: solid.
  EXPECT_NEAR(sceneDistance(objects, {-0.5, 0.0, 0.0}), -0.5, 1e-12);
}

TEST(SdfScene, GroupBoundsHoldEveryInsidePoint) {
  // A smooth union of two spheres (it swells by up to blend / 4 between them) and a
  // torus: every point found inside the scene lies inside some group's sphere.
  SdfObjectDesc a = makeObject(SdfType::Sphere, {0.0, 0.0, 0.0});
  SdfObjectDesc b = makeObject(SdfType::Sphere, {2.2, 0.3, 0.0}, SdfOp::SmoothUnion);
  b.radiusMetres = 0.7;
  b.blendMetres = 1.2;
  SdfObjectDesc t = makeObject(SdfType::Torus, {-3.0, 0.0, 1.0});
  t.radiusMetres = 1.0;
  t.tubeMetres = 0.3;
  t.rotationDeg = {0.0, 50.0, 0.0};
  const std::vector<SdfObjectDesc> objects = {a, b, t};
  const std::vector<SdfGroup> groups = sdfGroups(objects);
  ASSERT_EQ(groups.size(), 2u);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-5.0, 5.0);
  int inside = 0;
  for (int i = 0; i < 200000; ++i) {
    const dvec3 p(u(rng), u(rng) * 0.5, u(rng) * 0.5);
    if (sceneDistance(objects, p) > 0.0) continue;
    ++inside;
    bool held = false;
    for (const SdfGroup& g : groups) held |= glm::length(p - g.centre) <= g.radius;
    ASSERT_TRUE(held) << p.x << "," << p.y << "," << p.z;
  }
  EXPECT_GT(inside, 1000);
}

TEST(SdfScene, EveryTypesBoundsHoldItsInterior) {
  // For each type, random points in a cube twice the bound's size: every one inside the
  // shape lies inside its local box (objectLocalHalfExtent) and its bounding sphere. (The
  // Mandelbox's old box, [-4, 4]^3, cut the set, which fills [-6, 6]^3.)
  std::mt19937 rng(11);
  for (int t = 0; t <= int(SdfType::Mandelbox); ++t) {
    SdfObjectDesc o = makeObject(SdfType(t), {0.0, 0.0, 0.0});
    o.radiusMetres = 1.0, o.heightMetres = 2.0, o.topRadiusMetres = 0.4, o.size = {1.5, 0.8, 2.2};
    o.roundingMetres = 0.2, o.tubeMetres = 0.3;
    const dvec3 e = objectLocalHalfExtent(o);
    const double r = objectBoundRadius(o);
    std::uniform_real_distribution<double> u(-2.0 * r, 2.0 * r);
    int inside = 0;
    for (int i = 0; i < 200000; ++i) {
      const dvec3 p(u(rng), u(rng), u(rng));
      if (objectDistance(o, p) > 0.0) continue;
      ++inside;
      ASSERT_TRUE(std::abs(p.x) <= e.x && std::abs(p.y) <= e.y && std::abs(p.z) <= e.z)
          << "type " << t << " at " << p.x << "," << p.y << "," << p.z;
      ASSERT_LE(glm::length(p), r) << "type " << t;
    }
    EXPECT_GT(inside, 50) << "type " << t;
  }
}
