// The load a box wall carries through friction, against its closed form.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "polydem/dynamics/rotation.hpp"

#include "polydem/dynamics/world.hpp"
#include "polydem/geometry/convex_shape.hpp"
#include "polydem/scenes/shear_box.hpp"
#include "shear_fixtures.hpp"

using namespace polydem;

using polydem::test::cube;

namespace {
Quat4 axis_angle(const Vec3& axis, double angle) {
  const Vec3 a = axis.normalized() * std::sin(angle / 2);
  return {std::cos(angle / 2), a.x(), a.y(), a.z()};
}
}  // namespace

// A block pressed with force N against a wall that moves up, and pulled down
// harder than friction can hold it, slides: the wall carries the normal
// force N and the friction mu N, downward (the block drags it down).
TEST(BoxWalls, FrictionLoadOfASlidingBlockIsMuTimesTheNormalForce) {
  const double a = 0.02, n = 50.0, mu = 0.3;
  WorldSettings s;
  s.laws.law = ContactLaw::manifold;
  s.laws.material.kn = 1e6;
  s.laws.restitution = 0.2;
  World w(s);
  const std::uint32_t shape = w.add_shape(cube(a));
  const std::uint32_t b = w.add_polyhedron(shape, w.polyhedron_mass(shape, 2650), Vec3(a / 2 + n / 1e6, 0, 0), {1, 0, 0, 0},
                                           BodyKind::force_driven);
  w.set_applied_load(b, Vec3(-n, 0, -3 * mu * n));
  Wall wall = Wall::plane(Vec3::Zero(), Vec3::UnitX(), mu);
  wall.velocity = Vec3(0, 0, 0.01);
  const std::uint32_t wi = w.add_wall(wall);
  w.step(20000);  // the normal oscillation dies out; the block slides down
  EXPECT_LT(w.velocity(b).z(), 0.0);
  const Vec3 f = w.wall(wi).force;
  EXPECT_NEAR(f.x(), -n, 1e-6 * n);
  EXPECT_NEAR(f.z(), -mu * n, 1e-6 * n);
  EXPECT_NEAR(f.y(), 0.0, 1e-9 * n);
}

// The same block pressed against one side of the shear box: the box's force
// bookkeeping puts the load on the right half.
TEST(BoxWalls, BoxForcesGoToTheHalfThatCarriesThem) {
  const double a = 0.02, n = 20.0, mu = 0.25;
  ShearBox box{0.1, 0.1, 0.04, 0.04, 0.0};
  WorldSettings s;
  s.laws.material.kn = 1e6;
  s.laws.restitution = 0.2;
  World w(s);
  ShearBoxWalls walls = add_shear_box(w, box, 0.1, mu);
  add_plate(w, walls, box, 0.095, 0.0);
  const std::uint32_t shape = w.add_shape(cube(a));
  // Against the upper half's x = L side, in mid-air (no gravity).
  const std::uint32_t b = w.add_polyhedron(shape, w.polyhedron_mass(shape, 2650),
                                           Vec3(box.length - a / 2 - n / 1e6, 0.05, 0.08), {1, 0, 0, 0},
                                           BodyKind::force_driven);
  w.set_applied_load(b, Vec3(n, 0, -1.2 * mu * n));
  w.step(3000);  // the normal oscillation dies out; the block slides down, still in the upper half
  ASSERT_GT(w.position(b).z() - a / 2, box.lower_height);
  const BoxForces f = box_forces(w, walls);
  EXPECT_NEAR(f.upper.x(), n, 1e-6 * n);
  EXPECT_NEAR(f.upper.z(), -mu * n, 1e-6 * n);
  EXPECT_EQ(f.lower.norm(), 0.0);
  EXPECT_EQ(f.plate.norm(), 0.0);
}

// Once the halves are offset by the whole shear, where they no longer
// overlap the box is closed by the x sides' solids: the lower x = 0 side's
// top (under the upper half's grains at 0 < x < d) and the upper x = L side's
// underside (over the lower half's grains at L < x < L + d). Small spheres
// and cubes (4 r well below d) thrown at the plane there, from below
// and from above, never cross it.
TEST(BoxWalls, TheOffsetHalvesLeaveNoOpeningAtThePlane) {
  const double d = 0.03, dmax = 0.02, r = 0.0025;
  ShearBox box{0.1, 0.1, 0.04, 0.04, 0.0};
  for (ContactLaw law : {ContactLaw::point, ContactLaw::manifold}) {
    WorldSettings s;
    s.laws.law = law;
    s.laws.material.kn = 2e5;
    s.laws.restitution = 0.5;
    s.laws.material.friction = 0.3;
    s.gravity = Vec3::Zero();
    World w(s);
    ShearBoxWalls walls = add_shear_box(w, box, 0.1, 0.0, dmax, d);
    for (std::uint32_t i : walls.lower) w.wall(i).centre.x() += d;
    w.wall(walls.floor).centre.x() += d;
    const auto shp = w.add_shape(cube(1.6 * r));
    const BodyMass m = w.polyhedron_mass(shp, 2650);
    struct Throw {
      std::uint32_t body;
      bool from_below;
    };
    std::vector<Throw> thrown;
    int k = 0;
    for (bool below : {true, false})
      for (double f : {0.15, 0.5, 0.85})
        for (bool sphere : {true, false}) {
          // below: in the lower half past x = L, rising; above: in the upper half before x = d, falling
          const double x = below ? box.length + f * d : f * d;
          const Vec3 start(x, 0.005 + 3.2 * k * r, box.lower_height + (below ? -3 : 3) * r);
          const auto b = sphere ? w.add_sphere(r, World::sphere_mass(r, 2650), start)
                                : w.add_polyhedron(shp, m, start, axis_angle(Vec3(1, 0.4, 0.2 * k), 0.9 * k));
          w.set_velocity(b, Vec3(0.3, 0, below ? 3.0 : -3.0));
          thrown.push_back({b, below});
          ++k;
        }
    double worst = 1;
    for (int i = 0; i < 200; ++i) {
      w.step(100);
      for (const Throw& t : thrown) {
        const double z = w.position(t.body).z() - box.lower_height;
        worst = std::min(worst, t.from_below ? -z : z);
      }
    }
    EXPECT_GT(worst, 0.5 * r) << to_string(law) << ": a pebble crossed the plane where the halves no longer overlap";
  }
}
