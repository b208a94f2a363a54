// The load a box wall carries through friction, against its closed form.
#include <gtest/gtest.h>

#include <vector>

#include "polydem/dynamics/world.hpp"
#include "polydem/geometry/convex_shape.hpp"
#include "polydem/scenes/shear_box.hpp"
#include "shear_fixtures.hpp"

using namespace polydem;

using polydem::test::cube;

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
