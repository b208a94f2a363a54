// Cut particles at the extremes (zeta near 0 and 1, 60 planes, nearly
// parallel planes): the exact polyhedral volume against the exact volume of
// the curved body (ball cut by the same planes), within the tessellation bound.
//
// The bound (inscribed sphere polyhedron P of radius R, inradius r_in = the
// smallest distance from the centre to a face plane; H the intersection of the
// half-spaces, which contains the centre):
//     B(r_in) ∩ H  ⊂  P ∩ H  ⊂  B(R) ∩ H.
// In polar form about the centre, with rho(w) = min(R, distance to H's
// boundary along w), V_c = ∫ rho^3 / 3 dw and V_p >= ∫ min(rho, r_in)^3 / 3 dw, so
// V_c - V_p <= ∫ (rho^3 - r_in^3)+ / 3 dw <= (1 - (r_in / R)^3) V_c
// (rho <= R). Hence, whatever the planes,
//     0 <= (V_c - V_p) / V_c <= 1 - (r_in / R)^3,
// and 1 - r_in / R = 1 - cos(alpha) ~ alpha^2 / 2 falls 4x per icosphere level
// (alpha the angular circumradius of the largest face). The inputs are snapped
// to 2^-30 (ParticleSpec::grid_bits), which moves the sphere's vertices by up
// to 1e-9 R outside the ball: a slack of 1e-8 on both sides.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

#include "polydem/geometry/curved_body.hpp"
#include "polydem/geometry/cut_particle.hpp"
#include "../sanitized.hpp"

using namespace polydem;

namespace {

constexpr double kSnapSlack = 1e-8;

/// The coarse and the fine icosphere level (642 and 10242 vertices; 2562
/// under sanitizers, where exact arithmetic is ~10x slower).
constexpr int kCoarse = 3;
constexpr int kFine = kSanitized ? 4 : 5;
/// The deficit must fall by at least half the expected 4x per level.
const double kMinFall = std::pow(4.0, kFine - kCoarse) / 2;
constexpr int kPlaneBits = 40;

/// 1 - (r_in / R)^3 of the inscribed icosphere of the given level.
double tessellation_bound(int level) {
  const ConvexShape s = ConvexShape::from_points(sphere_points({SphereTessellation::icosphere, level, SphereFit::inscribed}, 1.0));
  double r_in = 1;
  for (const Plane& p : s.face_planes) r_in = std::min(r_in, p.offset);
  return 1 - r_in * r_in * r_in;
}

/// (V_c - V_p) / V_c with V_c recomputed from the recorded (snapped) half-spaces.
double relative_deficit(const CutParticle& p) {
  std::vector<Plane> planes;
  for (const HalfSpace& h : p.half_spaces) {
    const double len = h.normal.norm();
    planes.push_back({h.normal / len, h.offset / len * p.radius});
  }
  const double vc = curved_body_volume(p.radius, planes);
  EXPECT_NEAR(vc, p.curved_volume, 1e-13 * vc) << "recorded curved volume";
  return (vc - p.props.volume) / vc;
}

ParticleSpec spec_at(int level, int planes, std::vector<double> zeta_set, double l_min = 0.3) {
  ParticleSpec s;
  s.sphere = {SphereTessellation::icosphere, level, SphereFit::inscribed};
  s.cuts.plane_count = planes;
  s.cuts.zeta_set = std::move(zeta_set);
  s.cuts.l_min = l_min;
  s.cuts.normals = NormalScheme::uniform;
  return s;
}

/// Checks the bound at the coarse and the fine level and that the deficit
/// falls with the level (4x per level expected, half of it asserted).
void check_levels(const ParticleSpec& base, std::uint64_t seed, double radius, const char* what) {
  double deficit[2] = {0, 0};
  const int levels[2] = {kCoarse, kFine};
  for (int i = 0; i < 2; ++i) {
    ParticleSpec s = base;
    s.sphere.resolution = levels[i];
    const CutParticle p = ParticleFactory(s).make(radius, seed);
    std::string why;
    EXPECT_TRUE(p.shape.is_valid(&why)) << what << ": " << why;
    EXPECT_LT(std::abs(p.conversion.relative_volume_change), 1e-8) << what;
    deficit[i] = relative_deficit(p);
    const double bound = tessellation_bound(levels[i]);
    EXPECT_GE(deficit[i], -kSnapSlack) << what << ", level " << levels[i] << ": polyhedron larger than the curved body";
    EXPECT_LE(deficit[i], bound + kSnapSlack) << what << ", level " << levels[i];
    std::printf("%s seed %llu level %d: effective cuts %d, V_p / V_c = %.9f, deficit %.3e (bound %.3e)\n", what,
                static_cast<unsigned long long>(seed), levels[i], p.effective_cuts, p.props.volume / p.curved_volume,
                deficit[i], bound);
  }
  EXPECT_LT(deficit[1], deficit[0] / kMinFall) << what << ": no convergence with the tessellation";
}

}  // namespace

TEST(Extremes, TessellationBoundFallsFourfoldPerLevel) {
  double previous = 1;
  for (int level = 1; level <= 5; ++level) {
    const double b = tessellation_bound(level);
    if (level > 1) {
      EXPECT_GT(previous / b, 3.5) << "level " << level;
      EXPECT_LT(previous / b, 4.5) << "level " << level;
    }
    previous = b;
  }
  EXPECT_LT(previous, 1e-3);  // level 5 (10242 vertices)
}

TEST(Extremes, ZetaNearZeroAndOneApproachTheCurvedVolume) {
  for (double zeta : {1e-9, 1e-4, 0.999999, 1.0}) {
    char what[64];
    std::snprintf(what, sizeof what, "zeta %g, 3 planes", zeta);
    check_levels(spec_at(kCoarse, 3, {zeta}), zeta < 0.5 ? 0 : 3, 0.01, what);
  }
}

// 60 shallow planes (zeta 0.02 to 0.1): a many-faceted body that keeps
// spherical surface between its cuts.
TEST(Extremes, SixtyShallowPlanesApproachTheCurvedVolume) {
  for (std::uint64_t seed : {0ull, 1ull})
    check_levels(spec_at(kCoarse, 60, {0.02, 0.05, 0.1}), seed, 0.03, "60 shallow planes");
}

// 60 planes with zeta uniform in (0.05, 1]: the cuts meet inside the
// inscribed ball, no spherical surface is left, and the polyhedron is the
// curved body itself (V_p = V_c to round-off at any level; level 2 here).
TEST(Extremes, SixtyDeepPlanesLeaveThePolytopeItself) {
  for (std::uint64_t seed : {1ull}) {
    const CutParticle p = ParticleFactory(spec_at(2, 60, {}, 0.05)).make(0.03, seed);
    std::string why;
    EXPECT_TRUE(p.shape.is_valid(&why)) << why;
    EXPECT_GT(p.effective_cuts, 15);
    const double d = relative_deficit(p);
    EXPECT_LT(std::abs(d), 1e-12) << "seed " << seed;
    std::printf("60 deep planes seed %llu: effective cuts %d, deficit %.3e\n", static_cast<unsigned long long>(seed),
                p.effective_cuts, d);
  }
}

// Exact construction directly from planes: two planes 1e-10 rad apart, and
// ten planes 1e-9 rad and 1e-12 R apart (slivers, near-coincident vertices).
TEST(Extremes, NearlyParallelPlanesApproachTheCurvedVolume) {
  struct Case {
    const char* what;
    std::vector<HalfSpace> planes;
  };
  std::vector<Case> cases;
  cases.push_back({"two planes 1e-10 rad apart",
                   {{Vec3(0.6, 0.8, 0.0), 0.6}, {Vec3(0.6, 0.8, 1e-10).normalized(), 0.6}}});
  Case ten{"ten planes 1e-9 rad apart", {}};
  for (int k = 0; k < 10; ++k) ten.planes.push_back({Vec3(0.48, 0.6, 0.64 + 1e-9 * k).normalized(), 0.55 + 1e-12 * k});
  cases.push_back(ten);
  for (const Case& c : cases) {
    // planes snapped to 2^-40 (keeps the 1e-10 rad angles to 1 %, the 1e-12
    // offsets to 10 %; unsnapped 53-bit planes make the exact rationals grow
    // and level 5 takes minutes): the snapped planes are what is cut
    std::vector<HalfSpace> snapped = c.planes;
    for (HalfSpace& h : snapped) {
      for (int k = 0; k < 3; ++k) h.normal[k] = snap_to_grid(h.normal[k], kPlaneBits);
      h.offset = snap_to_grid(h.offset, kPlaneBits);
    }
    std::vector<Plane> curved;
    for (const HalfSpace& h : snapped) curved.push_back({h.normal / h.normal.norm(), h.offset / h.normal.norm()});
    const double vc = curved_body_volume(1.0, curved);
    double deficit[2] = {0, 0};
    const int levels[2] = {kCoarse, kFine};
    for (int i = 0; i < 2; ++i) {
      // the sphere's vertices snapped to 2^-30 as ParticleFactory does (small
      // rationals); the planes are kept as given, with their tiny angles
      std::vector<Vec3> pts = sphere_points({SphereTessellation::icosphere, levels[i], SphereFit::inscribed}, 1.0);
      for (Vec3& v : pts)
        for (int k = 0; k < 3; ++k) v[k] = snap_to_grid(v[k], 30);
      ExactPolyhedron p = ExactPolyhedron::hull(pts);
      int effective = 0;
      for (const HalfSpace& h : snapped) effective += p.clip(h);
      EXPECT_GE(effective, 2) << c.what << ": the later planes must still cut slivers";
      // the exact validity check is quadratic: level 3 only (minutes at level 5)
      if (levels[i] == kCoarse) ASSERT_TRUE(p.is_valid_exact()) << c.what;
      const MassProperties m = p.mass_properties();
      ShapeConversionReport rep;
      const ConvexShape s = p.to_convex_shape(m, {}, &rep);
      std::string why;
      EXPECT_TRUE(s.is_valid(&why)) << c.what << ": " << why;
      EXPECT_LT(std::abs(rep.relative_volume_change), 1e-8) << c.what;
      deficit[i] = (vc - m.volume) / vc;
      const double bound = tessellation_bound(levels[i]);
      EXPECT_GE(deficit[i], -kSnapSlack) << c.what << ", level " << levels[i];
      EXPECT_LE(deficit[i], bound + kSnapSlack) << c.what << ", level " << levels[i];
      std::printf("%s level %d: V_p / V_c = %.9f, deficit %.3e (bound %.3e)\n", c.what, levels[i], m.volume / vc,
                  deficit[i], bound);
    }
    EXPECT_LT(deficit[1], deficit[0] / kMinFall) << c.what;
  }
}
