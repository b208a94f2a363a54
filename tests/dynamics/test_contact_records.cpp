// World::contacts() against the forces the World applies: an independent
// bookkeeping check. For every free body, its recorded contact forces plus
// gravity equal World::force(body), and (point laws, no couples) the moments
// of those forces about its centre equal World::torque(body); for every wall
// the recorded forces on it sum to Wall::force and their moments about its
// centre to Wall::torque. The scene mixes clumps, spheres and polyhedra in a
// small box under gravity, so clump-clump, clump-sphere, clump-polyhedron and
// clump-wall contacts (with sliding and several members per pair) all occur.
#include <gtest/gtest.h>

#include <map>
#include <numbers>

#include "dyn_fixtures.hpp"
#include "polydem/util/random.hpp"

using namespace polydem;

namespace {

/// Mass and principal moments of members treated as disjoint spheres about
/// the body origin (diagonal only): exact enough for a bookkeeping test.
BodyMass clump_mass(const std::vector<ClumpMember>& mem, double rho) {
  BodyMass m{0, Vec3::Zero()};
  for (const ClumpMember& c : mem) {
    const double ms = rho * 4.0 / 3.0 * std::numbers::pi * c.radius * c.radius * c.radius;
    m.mass += ms;
    const Vec3 x2 = c.centre.cwiseProduct(c.centre);
    m.inertia += Vec3::Constant(0.4 * ms * c.radius * c.radius) + ms * Vec3(x2.y() + x2.z(), x2.x() + x2.z(), x2.x() + x2.y());
  }
  return m;
}

World mixed_box(ContactLaw law) {
  WorldSettings s;
  s.laws.law = law;
  s.laws.material.kn = 1e5;
  s.laws.material.friction = 0.5;
  s.laws.restitution = 0.5;  // the dashpot is part of the recorded normal force
  s.gravity = Vec3(0, 0, -9.81);
  const double r = 0.006;
  // volume: a flat reference face of R^2 (the pebble's cut face, 2.6 R^2, is
  // then (2.6)^2 kn stiff), so 0.4 s takes a few times the linear laws' step
  // count (the default sphere-pair calibration is far stiffer on faces)
  s.laws.volume_reference_area = 1.3 * r * 1.3 * r;
  World w(s);
  Random rng(11);
  const auto shape = w.add_shape(test::cut_sphere_shape(1.3 * r, 40, 0.4));
  const int side = 3;
  for (int i = 0; i < 27; ++i) {
    const Vec3 x(0.022 * (i % side) + 0.002 * rng.uniform(), 0.022 * ((i / side) % side) + 0.002 * rng.uniform(),
                 0.015 + 0.022 * (i / (side * side)));
    const Quat4 q{rng.uniform() - 0.5, rng.uniform() - 0.5, rng.uniform() - 0.5, rng.uniform() - 0.5};
    if (i % 3 == 2) {
      w.add_sphere(r, World::sphere_mass(r, 2650), x);
    } else if (i % 9 == 3) {
      w.add_polyhedron(shape, w.polyhedron_mass(shape, 2650), x, q);
    } else {
      // 3 or 5 overlapping members along a bent line (more than 4 may touch one neighbour)
      std::vector<ClumpMember> mem;
      const int n = i % 2 ? 5 : 3;
      for (int k = 0; k < n; ++k) {
        const double t = k - 0.5 * (n - 1);
        mem.push_back({Vec3(0.7 * r * t, 0.2 * r * t * t, 0.1 * r * t), r * (0.8 + 0.1 * (k % 3))});
      }
      w.add_clump(mem, clump_mass(mem, 2650), x, q);
    }
  }
  const double lo = -0.012, hi = 0.022 * (side - 1) + 0.012;
  w.add_wall(Wall::plane(Vec3::Zero(), Vec3::UnitZ(), 0.4));
  w.add_wall(Wall::plane(Vec3(lo, 0, 0), Vec3::UnitX(), 0.3));
  w.add_wall(Wall::plane(Vec3(hi, 0, 0), -Vec3::UnitX()));
  w.add_wall(Wall::plane(Vec3(0, lo, 0), Vec3::UnitY(), 0.3));
  // a finite wall: members also touch its edges
  w.add_wall(Wall::rectangle(Vec3(0.5 * (lo + hi), hi, 0.03), -Vec3::UnitY(), Vec3::UnitX(), 0.5 * (hi - lo), 0.03));
  return w;
}

const char* kind_name(ShapeKind k) {
  return k == ShapeKind::clump ? "clump" : k == ShapeKind::sphere ? "sphere" : "polyhedron";
}

struct Sums {
  std::vector<Vec3> body_f, body_t, wall_f, wall_t;
  double scale = 0;  ///< largest recorded force magnitude [N]
};

Sums sum_records(const World& w, const std::vector<ContactRecord>& rec) {
  Sums s;
  s.body_f.assign(w.body_count(), Vec3::Zero());
  s.body_t.assign(w.body_count(), Vec3::Zero());
  s.wall_f.assign(w.wall_count(), Vec3::Zero());
  s.wall_t.assign(w.wall_count(), Vec3::Zero());
  for (const ContactRecord& c : rec) {
    const Vec3 f = c.normal_force + c.tangential_force;  // on b
    s.scale = std::max(s.scale, f.norm());
    const std::uint32_t a = c.body_a;
    s.body_f[a] -= f;
    s.body_t[a] -= (c.point - w.position(a)).cross(f);
    if (c.wall) {
      s.wall_f[c.body_b] += f;
      s.wall_t[c.body_b] += (c.point - w.wall(c.body_b).centre).cross(f);
    } else {
      s.body_f[c.body_b] += f;
      s.body_t[c.body_b] += (c.point - w.position(c.body_b)).cross(f);
    }
  }
  return s;
}

}  // namespace

class ContactRecords : public ::testing::TestWithParam<ContactLaw> {};

TEST_P(ContactRecords, SumToTheAppliedForcesOfEveryBodyAndWall) {
  World w = mixed_box(GetParam());
  const bool torques = GetParam() != ContactLaw::volume;  // the volume law's couple is not a point force
  const double dt = w.time_step().used;
  std::vector<ContactRecord> rec;
  std::size_t clump_clump = 0, clump_wall = 0, sliding = 0, multi = 0;
  const int checks = 30;
  for (int k = 0; k < checks; ++k) {
    w.step(static_cast<int>(0.4 / checks / dt * test::test_scale()) + 1);
    w.contacts(rec);
    const Sums s = sum_records(w, rec);
    const double tol_f = 1e-9 * s.scale + 1e-12, tol_t = tol_f * 0.05;
    for (std::uint32_t b = 0; b < w.body_count(); ++b) {
      const Vec3 expect = s.body_f[b] + w.mass(b) * w.settings().gravity;
      EXPECT_LT((w.force(b) - expect).norm(), tol_f + 1e-12 * w.mass(b) * 9.81)
          << "body " << b << " (" << kind_name(w.shape_kind(b)) << ") at step " << w.step_count() << ": force "
          << w.force(b).transpose() << ", records + gravity " << expect.transpose();
      if (torques)
        EXPECT_LT((w.torque(b) - s.body_t[b]).norm(), tol_t)
            << "body " << b << " (" << kind_name(w.shape_kind(b)) << ") at step " << w.step_count();
    }
    for (std::uint32_t i = 0; i < w.wall_count(); ++i) {
      EXPECT_LT((w.wall(i).force - s.wall_f[i]).norm(), tol_f) << "wall " << i << " at step " << w.step_count();
      if (torques) EXPECT_LT((w.wall(i).torque - s.wall_t[i]).norm(), tol_t) << "wall " << i;
    }
    // what the scene exercised
    std::map<std::pair<std::uint32_t, std::uint32_t>, int> per_pair;
    for (const ContactRecord& c : rec) {
      const bool ca = w.shape_kind(c.body_a) == ShapeKind::clump;
      if (c.wall) clump_wall += ca;
      else clump_clump += ca && w.shape_kind(c.body_b) == ShapeKind::clump;
      sliding += c.sliding;
      if (!c.wall) multi += ++per_pair[{c.body_a, c.body_b}] == 2;
    }
  }
  EXPECT_GT(clump_clump, 0u);
  EXPECT_GT(clump_wall, 0u);
  EXPECT_GT(sliding, 0u);
  EXPECT_GT(multi, 0u) << "some pair has several contact points";
}

INSTANTIATE_TEST_SUITE_P(Laws, ContactRecords,
                         ::testing::Values(ContactLaw::point, ContactLaw::manifold, ContactLaw::volume),
                         [](const auto& info) { return to_string(info.param); });

// World::memory_bytes counts the bodies' arrays and the candidate pairs' slots:
// 64 spheres apart hold at least their ten per-body vectors (240 bytes each),
// and the same spheres in touching rows hold, on top, a slot (hundreds of
// bytes) per touching pair.
TEST(ContactRecords, MemoryBytesCountsBodiesAndTheirPairs) {
  auto world = [](double pitch) {
    WorldSettings s;
    s.dt = 1e-5;
    World w(s);
    for (int i = 0; i < 64; ++i)
      w.add_sphere(0.01, World::sphere_mass(0.01, 2650), Vec3(pitch * (i % 8), pitch * (i / 8), 0));
    w.step(1);
    return w;
  };
  const World apart = world(0.05), touching = world(0.0199);
  EXPECT_EQ(apart.contact_count(), 0u);
  EXPECT_EQ(touching.contact_count(), 112u);  // 8 rows and 8 columns of 7 pairs
  EXPECT_GE(apart.memory_bytes(), 64u * 240u);
  EXPECT_LT(apart.memory_bytes(), 64u * 4096u);
  EXPECT_GE(touching.memory_bytes(), apart.memory_bytes() + 112u * 300u);
}
