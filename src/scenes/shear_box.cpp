#include "polydem/scenes/shear_box.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace polydem {

namespace {

/// The four side walls of one half between heights z0 and z1, normals inward.
std::array<Wall, 4> sides(const ShearBox& b, double z0, double z1, double friction) {
  const double zc = 0.5 * (z0 + z1), hz = 0.5 * (z1 - z0);
  const double hx = 0.5 * b.length, hy = 0.5 * b.width;
  return {Wall::rectangle({0, hy, zc}, Vec3::UnitX(), Vec3::UnitY(), hy, hz, friction),
          Wall::rectangle({b.length, hy, zc}, -Vec3::UnitX(), Vec3::UnitY(), hy, hz, friction),
          Wall::rectangle({hx, 0, zc}, Vec3::UnitY(), Vec3::UnitX(), hx, hz, friction),
          Wall::rectangle({hx, b.width, zc}, -Vec3::UnitY(), Vec3::UnitX(), hx, hz, friction)};
}

/// The upper sides between the plane and `top`, the x = 0 side reaching `overlap` below.
std::array<Wall, 4> upper_sides(const ShearBox& b, double top, double friction, double overlap) {
  auto w = sides(b, b.lower_height + b.gap, top, friction);
  w[0] = sides(b, b.lower_height + b.gap - overlap, top, friction)[0];
  return w;
}

/// Over the rectangle `r` (its u, v extents, plane excluded)?
bool over(const Wall& r, const Vec3& p) {
  const Vec3 d = p - r.centre;
  return std::abs(d.dot(r.u)) <= r.half_u && std::abs(d.dot(r.v)) <= r.half_v;
}

/// Deepest point [m] of body b behind the plane of `fresh` that is over
/// `fresh` but not over `old` (same plane); 0 when none or when the body's
/// centre is behind the plane (the wall does not act on it).
double depth_in_added_part(const World& w, std::uint32_t b, const Wall& old, const Wall& fresh) {
  const Pose pose = w.pose(b);
  if (fresh.normal.dot(pose.position - fresh.centre) <= 0) return 0;
  double deepest = 0;
  auto take = [&](const Vec3& p) {
    const double d = -fresh.normal.dot(p - fresh.centre);
    if (d > deepest && over(fresh, p) && !over(old, p)) deepest = d;
  };
  const double s = w.scale(b);
  switch (w.shape_kind(b)) {
    case ShapeKind::sphere: take(pose.position - w.sphere_radius(b) * fresh.normal); break;
    case ShapeKind::clump:
      for (const ClumpMember& m : w.clump_members(b)) take(pose.to_world(s * m.centre) - s * m.radius * fresh.normal);
      break;
    case ShapeKind::polyhedron:
      for (const Vec3& v : w.shape(w.shape_of(b)).vertices) take(pose.to_world(s * v));
      break;
  }
  return deepest;
}

}  // namespace

ShearBoxWalls add_shear_box(World& world, const ShearBox& box, double top, double wall_friction, double overlap,
                            double max_offset) {
  ShearBoxWalls w;
  const double thickness = max_offset > 0 || overlap > 0 ? max_offset + 2 * overlap : 0;
  Wall floor = Wall::rectangle({0.5 * box.length, 0.5 * box.width, 0}, Vec3::UnitZ(), Vec3::UnitX(), 0.5 * box.length,
                               0.5 * box.width, wall_friction);
  floor.thickness = thickness;
  w.floor = world.add_wall(floor);
  auto lower = sides(box, 0, box.lower_height, wall_friction);
  lower[1] = sides(box, 0, box.lower_height + overlap, wall_friction)[1];
  auto upper = upper_sides(box, top, wall_friction, overlap);
  for (int i = 0; i < 4; ++i) lower[i].thickness = upper[i].thickness = thickness;
  for (int i = 0; i < 4; ++i) w.lower[i] = world.add_wall(lower[i]);
  for (int i = 0; i < 4; ++i) w.upper[i] = world.add_wall(upper[i]);
  w.top = top;
  w.overlap = overlap;
  return w;
}

double preparation_wall_top(const ShearBox& box, double column) { return column + 1e3 * box.height(); }

void set_upper_wall_top(World& world, ShearBoxWalls& walls, const ShearBox& box, double top) {
  const auto fresh_walls = upper_sides(box, top, 0, walls.overlap);
  if (top > walls.top) {
    for (int i = 0; i < 4; ++i) {
      const Wall& wall = world.wall(walls.upper[i]);
      const Wall& fresh = fresh_walls[i];
      for (std::uint32_t b = 0; b < world.body_count(); ++b) {
        const double deepest = depth_in_added_part(world, b, wall, fresh);
        if (deepest > 0) {
          std::ostringstream os;
          os << "raising the upper side walls from " << walls.top << " m to " << top << " m would put wall "
             << walls.upper[i] << " " << deepest << " m into body " << b
             << " (it is above the old top, across the wall's plane)";
          throw std::runtime_error(os.str());
        }
      }
    }
  }
  for (int i = 0; i < 4; ++i) {
    Wall& wall = world.wall(walls.upper[i]);
    const Wall& fresh = fresh_walls[i];
    wall.centre.z() = fresh.centre.z();
    wall.half_v = fresh.half_v;
    wall.half_u = fresh.half_u;
  }
  walls.top = top;
}

void add_plate(World& world, ShearBoxWalls& walls, const ShearBox& box, double z, double friction) {
  walls.plate = static_cast<int>(world.add_wall(Wall::rectangle({0.5 * box.length, 0.5 * box.width, z},
                                                                -Vec3::UnitZ(), Vec3::UnitX(), 0.5 * box.length,
                                                                0.5 * box.width, friction)));
}

double box_offset(const World& world, const ShearBoxWalls& walls, const ShearBox& box) {
  return world.wall(walls.floor).centre.x() - 0.5 * box.length;
}

void set_lower_box_velocity(World& world, const ShearBoxWalls& walls, const Vec3& v) {
  world.set_wall_velocity(walls.floor, v);
  for (std::uint32_t i : walls.lower) world.set_wall_velocity(i, v);
}

BoxForces box_forces(const World& world, const ShearBoxWalls& walls) {
  BoxForces f;
  f.lower = world.wall(walls.floor).force;
  for (std::uint32_t i : walls.lower) f.lower += world.wall(i).force;
  for (std::uint32_t i : walls.upper) f.upper += world.wall(i).force;
  if (walls.plate >= 0) f.plate = world.wall(static_cast<std::uint32_t>(walls.plate)).force;
  return f;
}

}  // namespace polydem
