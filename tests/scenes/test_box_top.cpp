// The top of the upper side walls: no particle leaves the box over it while
// the sample is made, and moving it never puts a wall into a particle
// (docs/stability.md, "A wall raised into a pebble"). The truths are
// geometric: the box's planes and a cube's known vertices.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "polydem/dynamics/world.hpp"
#include "polydem/geometry/convex_shape.hpp"
#include "polydem/scenes/shear_box.hpp"

using namespace polydem;

namespace {

constexpr double kA = 0.02;                                 // cube edge [m]
const ShearBox kBox{0.08, 0.08, 0.025, 0.025, 0.0};         // the study box
constexpr double kColumn = 0.125;                           // its placement column [m]

ConvexShape cube(double a) {
  std::vector<Vec3> v;
  for (int i = 0; i < 8; ++i) v.emplace_back(i & 1 ? a / 2 : -a / 2, i & 2 ? a / 2 : -a / 2, i & 4 ? a / 2 : -a / 2);
  return ConvexShape::from_points(v);
}

WorldSettings settings(double gravity) {
  WorldSettings s;
  s.laws.law = ContactLaw::manifold;
  s.laws.material.kn = 1e6;
  s.laws.restitution = 0.5;
  s.gravity = Vec3(0, 0, -gravity);
  s.threads = 1;
  return s;
}

/// A cube thrown from inside the box up over the column and against the
/// y = W side. Returns how far it got beyond that side's plane (its largest
/// vertex y - W over the flight) and whether its centre ended outside the
/// footprint.
struct Flight {
  double beyond = 0;
  bool centre_left = false;
};
Flight throw_cube(double top) {
  World w(settings(9.81));
  add_shear_box(w, kBox, top, 0.0, 0.02);
  const std::uint32_t shape = w.add_shape(cube(kA));
  const std::uint32_t b = w.add_polyhedron(shape, w.polyhedron_mass(shape, 2650), Vec3(0.04, 0.04, 0.10));
  w.set_velocity(b, Vec3(0, 0.3, 2.0));  // rises v^2 / 2g = 0.2 m, to 0.3 m: far above the column
  Flight f;
  while (w.time() < 0.6) {  // up and down again (0.41 s to the top of the box and back)
    w.step(20);
    const Pose p = w.pose(b);
    for (const Vec3& v : w.shape(shape).vertices) f.beyond = std::max(f.beyond, p.to_world(v).y() - kBox.width);
    const Vec3 c = w.position(b);
    f.centre_left = f.centre_left || c.y() > kBox.width || c.x() < 0 || c.x() > kBox.length;
  }
  return f;
}

}  // namespace

// The preparation walls hold a pebble that growth throws up: it bounces off
// the upper y = W side above the column and comes down inside. With the walls
// ending at the column top (as they did) it leaves the box over them: the
// failure this guards against.
TEST(BoxTop, APebbleThrownOverTheColumnStaysInTheBox) {
  const Flight held = throw_cube(preparation_wall_top(kBox, kColumn));
  // Penetration of the side: at most v_y sqrt(m / kn) (0.3 m/s, 21 g: 4.4e-5 m), with room.
  EXPECT_LT(held.beyond, 2e-4);
  EXPECT_FALSE(held.centre_left);
  const Flight open = throw_cube(kColumn);
  EXPECT_TRUE(open.centre_left);
  EXPECT_GT(open.beyond, kA);
}

// A cube above the upper walls' top with its centre inside and 9 mm of it
// beyond the y = W side (the study run's body 39 after an unfinished
// settling): raising the top over it would put wall upper[3] 9 mm into it,
// and the next step would blow up. set_upper_wall_top refuses and changes
// nothing.
TEST(BoxTop, RaisingTheUpperWallsIntoAPebbleIsRefused) {
  World w(settings(0));
  ShearBoxWalls walls = add_shear_box(w, kBox, kColumn, 0.0, 0.02);
  const std::uint32_t shape = w.add_shape(cube(kA));
  const double depth = 0.009;
  w.add_polyhedron(shape, w.polyhedron_mass(shape, 2650), Vec3(0.03, kBox.width + depth - kA / 2, kColumn + 0.011));
  const Wall before = w.wall(walls.upper[3]);
  try {
    set_upper_wall_top(w, walls, kBox, 0.2246);
    FAIL() << "raised the wall into the cube";
  } catch (const std::runtime_error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("wall " + std::to_string(walls.upper[3]) + " 0.009 m into body 0"), std::string::npos) << m;
  }
  EXPECT_EQ(walls.top, kColumn);
  EXPECT_EQ(w.wall(walls.upper[3]).centre, before.centre);
  EXPECT_EQ(w.wall(walls.upper[3]).half_v, before.half_v);
  // Lowering the top cannot cover anything new: allowed, and the side then
  // spans exactly lower_height .. top.
  set_upper_wall_top(w, walls, kBox, 0.1);
  const Wall& side = w.wall(walls.upper[3]);
  EXPECT_DOUBLE_EQ(side.centre.z() - side.half_v, kBox.lower_height);
  EXPECT_DOUBLE_EQ(side.centre.z() + side.half_v, 0.1);
}

// The same raise with the cube wholly inside the footprint is allowed, and
// the raised side spans lower_height .. top.
TEST(BoxTop, RaisingTheUpperWallsOverAPebbleInsideTheBoxIsAllowed) {
  World w(settings(0));
  ShearBoxWalls walls = add_shear_box(w, kBox, kColumn, 0.0, 0.02);
  const std::uint32_t shape = w.add_shape(cube(kA));
  w.add_polyhedron(shape, w.polyhedron_mass(shape, 2650), Vec3(0.03, kBox.width - kA / 2 - 1e-4, kColumn + 0.011));
  set_upper_wall_top(w, walls, kBox, 0.2246);
  EXPECT_EQ(walls.top, 0.2246);
  for (std::uint32_t i : walls.upper) {
    const Wall& side = w.wall(i);
    EXPECT_DOUBLE_EQ(side.centre.z() + side.half_v, 0.2246);
  }
  w.step(10);
  EXPECT_EQ(w.contact_count(), 0u);
}
