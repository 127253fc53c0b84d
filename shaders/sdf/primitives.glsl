// Signed distance functions of the primitives and their CSG operators, after Inigo
// Quilez, "Distance functions" (iquilezles.org/articles/distfunctions). Every primitive
// is exact (|grad d| = 1 outside, d is the true Euclidean distance), in its own local
// frame, y up, centred at the origin.
//
// Like terrain/surface.glsl this file is compiled twice: as GLSL (real = float) and as
// C++ (real = double, glm types; src/sdf/sdf.h), so that the CPU reference and the
// shader compute the same distances. Keep it in the common subset of GLSL and C++: no
// swizzles, no out parameters.
#ifndef TM_FN
#define TM_FN
#endif

TM_FN real sdLength2(vec2 v) { return sqrt(v.x * v.x + v.y * v.y); }
TM_FN real sdDot2(vec2 v) { return v.x * v.x + v.y * v.y; }

// Sphere of radius r.
TM_FN real sdSphere(vec3 p, real r) { return length(p) - r; }

// Box of half extents b.
TM_FN real sdBox(vec3 p, vec3 b) {
  vec3 q = abs(p) - b;
  return length(max(q, vec3(0.0))) + min(max(q.x, max(q.y, q.z)), real(0.0));
}

// Box of half extents b whose edges are rounded by r (the result stays within b).
TM_FN real sdRoundBox(vec3 p, vec3 b, real r) { return sdBox(p, b - vec3(r)) - r; }

// Torus in the xz plane: ring radius t.x, tube radius t.y.
TM_FN real sdTorus(vec3 p, vec2 t) {
  vec2 q = vec2(sdLength2(vec2(p.x, p.z)) - t.x, p.y);
  return sdLength2(q) - t.y;
}

// Capsule along y from -h to +h, radius r.
TM_FN real sdCapsule(vec3 p, real h, real r) {
  real y = p.y - clamp(p.y, -h, h);
  return length(vec3(p.x, y, p.z)) - r;
}

// Cylinder along y, half height h, radius r.
TM_FN real sdCylinder(vec3 p, real h, real r) {
  vec2 d = abs(vec2(sdLength2(vec2(p.x, p.z)), p.y)) - vec2(r, h);
  return min(max(d.x, d.y), real(0.0)) + sdLength2(max(d, vec2(0.0)));
}

// Capped cone along y from -h (radius r1) to +h (radius r2).
TM_FN real sdCappedCone(vec3 p, real h, real r1, real r2) {
  vec2 q = vec2(sdLength2(vec2(p.x, p.z)), p.y);
  vec2 k1 = vec2(r2, h);
  vec2 k2 = vec2(r2 - r1, 2.0 * h);
  vec2 ca = vec2(q.x - min(q.x, q.y < 0.0 ? r1 : r2), abs(q.y) - h);
  vec2 cb = q - k1 + k2 * clamp(dot(k1 - q, k2) / sdDot2(k2), real(0.0), real(1.0));
  real s = (cb.x < 0.0 && ca.y < 0.0) ? -1.0 : 1.0;
  return s * sqrt(min(sdDot2(ca), sdDot2(cb)));
}

// Hexagonal prism along z: h.x is the distance from the axis to each flat side, h.y the
// half length.
TM_FN real sdHexPrism(vec3 p, vec2 h) {
  // Fold into the sector where the flat side faces +y.
  real kx = -0.8660254037844386, ky = 0.5, kz = 0.5773502691896258;
  real ax = abs(p.x), ay = abs(p.y), az = abs(p.z);
  real f = 2.0 * min(kx * ax + ky * ay, real(0.0));
  ax -= f * kx;
  ay -= f * ky;
  real cx = clamp(ax, -kz * h.x, kz * h.x);
  real side = ay - h.x;
  real dx = sdLength2(vec2(ax - cx, side)) * (side < 0.0 ? -1.0 : 1.0);
  vec2 d = vec2(dx, az - h.y);
  return min(max(d.x, d.y), real(0.0)) + sdLength2(max(d, vec2(0.0)));
}

// CSG on two distances. The plain operators are exact outside for union; intersection
// and subtraction are bounds (never larger than the true distance), which is what
// sphere tracing needs.
TM_FN real opUnion(real a, real b) { return min(a, b); }
TM_FN real opIntersect(real a, real b) { return max(a, b); }
TM_FN real opSubtract(real a, real b) { return max(a, -b); }  // a minus b

// Smooth variants (polynomial smooth minimum, blend radius k): the result differs from
// the hard one by at most k / 4, and stays a distance bound.
TM_FN real opSmoothUnion(real a, real b, real k) {
  real h = max(k - abs(a - b), real(0.0)) / max(k, real(1e-12));
  return min(a, b) - h * h * k * 0.25;
}
TM_FN real opSmoothIntersect(real a, real b, real k) { return -opSmoothUnion(-a, -b, k); }
TM_FN real opSmoothSubtract(real a, real b, real k) { return -opSmoothUnion(-a, b, k); }

// Finite domain repetition (after Quilez, "Domain repetition"): count copies along each
// axis, spacing apart, centred on the origin; an axis with count 1 is not repeated.
// The offset, in spacings, of the copy whose cell holds p (clamped to the grid).
TM_FN vec3 repeatCell(vec3 p, vec3 spacing, vec3 count) {
  vec3 c = (count - vec3(1.0)) * 0.5;
  vec3 s = max(spacing, vec3(1e-20));
  return clamp(floor(p / s + c + vec3(0.5)) - c, -c, c);
}

// The neighbouring copy on p's side of its cell's centre, along each axis.
TM_FN vec3 repeatNeighbour(vec3 p, vec3 spacing, vec3 count) {
  vec3 c = (count - vec3(1.0)) * 0.5;
  vec3 id = repeatCell(p, spacing, count);
  vec3 u = p - spacing * id;
  vec3 side = vec3(u.x < 0.0 ? -1.0 : 1.0, u.y < 0.0 ? -1.0 : 1.0, u.z < 0.0 ? -1.0 : 1.0);
  return clamp(id + side, -c, c);
}

// A lower bound of the distance from p (relative to the grid's centre) to every copy
// that is not evaluated: those whose cell lies outside {id, nb} along some repeated axis.
// Along each such axis they fill two slabs of the grid, below and above; each copy lies
// within extent metres (half extents of a world-axis box) of its cell's centre, so the
// distance to the box holding a slab's copies bounds them. Unlike a constant half spacing it tends to the
// true distance away from the grid, which a penumbra estimate needs: it reads clearance
// as shadow.
TM_FN real repeatFarBound(vec3 p, vec3 spacing, vec3 count, vec3 id, vec3 nb, vec3 extent) {
  vec3 c = (count - vec3(1.0)) * real(0.5);
  real b = 1e30;
  for (int axis = 0; axis < 3; ++axis) {
    if (count[axis] < 1.5) continue;
    for (int side = 0; side < 2; ++side) {
      vec3 lo = -c, hi = c;
      if (side == 0) hi[axis] = min(id[axis], nb[axis]) - real(1.0);
      else lo[axis] = max(id[axis], nb[axis]) + real(1.0);
      if (lo[axis] > hi[axis]) continue;  // no cell there
      vec3 gap = max(max(lo * spacing - extent - p, p - hi * spacing - extent), vec3(0.0));
      b = min(b, length(gap));
    }
  }
  return b;
}

// --- Fractals: distance estimates that are lower bounds of the true distance, so that
// sphere tracing never oversteps (no fudge factor for the user to tune).

// Menger sponge (an iterated function system of box folds), unit cube [-1, 1]^3: the
// box distance, carved by a cross at every level and scale 1/3^i. Exact to within the
// carving at the deepest level.
TM_FN real sdMenger(vec3 p, int levels) {
  real d = sdBox(p, vec3(1.0));
  real s = 1.0;
  for (int i = 0; i < levels; ++i) {
    // Position within the current 3x3x3 cell, mapped to [-1, 1].
    vec3 a = vec3(p.x * s, p.y * s, p.z * s);
    a = vec3(a.x - 2.0 * floor(a.x * 0.5 + 0.5), a.y - 2.0 * floor(a.y * 0.5 + 0.5), a.z - 2.0 * floor(a.z * 0.5 + 0.5));
    s *= 3.0;
    vec3 r = abs(vec3(1.0) - 3.0 * abs(a));
    real da = max(r.x, r.y), db = max(r.y, r.z), dc = max(r.z, r.x);
    real c = (min(da, min(db, dc)) - 1.0) / s;
    d = max(d, c);
  }
  return d;
}

// Mandelbulb of power 8 (White & Nylander), the analytic estimate
// 0.5 * log(r) * r / |dr| from the running derivative (Hart, Sandin & Kauffman 1989).
// Far off the estimate oversteps (0.5 r log r exceeds r - 1.25 beyond r = e^2): there
// the distance to the sphere of radius 1.25 that holds the set is used instead.
//
// The power is taken without trigonometry (as Quilez's "Mandelbulb" article does): the
// polar angle from +z and the azimuth about it are kept as unit complex numbers,
// (z, rho) / r and (x, y) / rho, and multiplying both angles by 8 is three complex
// squarings of each. It is the same map as z -> r^8 (sin 8theta cos 8phi,
// sin 8theta sin 8phi, cos 8theta) with theta = acos(z / r) and phi = atan(y, x), with
// no acos, atan, sin or cos (on llvmpipe each is a long polynomial), and no acos to lose
// precision near the axis. On the axis (rho = 0) sin 8theta = 0, so the azimuth taken
// there is immaterial.
TM_FN vec2 sdComplexSquare(vec2 c) { return vec2(c.x * c.x - c.y * c.y, real(2.0) * c.x * c.y); }

TM_FN real sdMandelbulb(vec3 p, int iterations) {
  real rp = length(p);
  if (rp > 2.0) return rp - 1.25;
  vec3 z = p;
  real dr = 1.0, r = 0.0;
  for (int i = 0; i < iterations; ++i) {
    r = length(z);
    if (r > 2.0) break;
    real rho = sdLength2(vec2(z.x, z.y));
    vec2 polar = vec2(z.z, rho) / max(r, real(1e-12));
    vec2 azimuth = rho > real(1e-30) ? vec2(z.x, z.y) / rho : vec2(1.0, 0.0);
    polar = sdComplexSquare(sdComplexSquare(sdComplexSquare(polar)));
    azimuth = sdComplexSquare(sdComplexSquare(sdComplexSquare(azimuth)));
    real r2 = r * r;
    real r7 = r2 * r2 * r2 * r;  // not pow: that is a log and an exp per iteration
    dr = r7 * 8.0 * dr + 1.0;
    real zr = r7 * r;
    z = vec3(zr * polar.y * azimuth.x, zr * polar.y * azimuth.y, zr * polar.x) + p;
  }
  r = max(r, real(1e-12));
  return 0.5 * log(r) * r / dr;
}

// Mandelbox (Lowe 2010), scale 2: box fold, sphere fold, scale and translate; the
// estimate from the running scalar derivative.
// Far off, where float cannot follow its iterates, the distance to a sphere holding
// the set (radius 6.002 sqrt 3, as objectBoundRadius) stands in.
TM_FN real sdMandelbox(vec3 p, int iterations) {
  const real scale = 2.0, minR2 = 0.25, fixedR2 = 1.0;
  real rp = length(p);
  if (rp > 24.0) return rp - 10.41;
  vec3 z = p;
  real dr = 1.0;
  for (int i = 0; i < iterations; ++i) {
    z = clamp(z, vec3(-1.0), vec3(1.0)) * 2.0 - z;  // box fold
    real r2 = dot(z, z);
    if (r2 < minR2) {
      z = z * (fixedR2 / minR2);
      dr = dr * (fixedR2 / minR2);
    } else if (r2 < fixedR2) {
      z = z * (fixedR2 / r2);
      dr = dr * (fixedR2 / r2);
    }
    z = z * scale + p;
    dr = dr * abs(scale) + 1.0;
  }
  // The escape radius |scale| - 1 of a scale-2 box, and the shell left after the last
  // iteration, |scale|^(1 - n): negative inside the set, a lower bound outside.
  return (length(z) - (abs(scale) - 1.0)) / abs(dr) - pow(abs(scale), real(1 - iterations));
}
