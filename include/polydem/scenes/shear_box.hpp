#pragma once
// The shear box as walls of a World: the lower half (floor and four sides)
// moves along +x, the upper half (four sides) is held, and the loading plate
// closes the top under servo control. Frame: the lower box's inner corner at
// the origin when the test starts, x the shear direction, z up.
#include <array>
#include <cstdint>

#include "polydem/dynamics/world.hpp"
#include "polydem/scenes/shear_test_spec.hpp"

namespace polydem {

struct ShearBoxWalls {
  std::uint32_t floor = 0;
  std::array<std::uint32_t, 4> lower{};  ///< x = 0, x = L, y = 0, y = W sides of the lower half
  std::array<std::uint32_t, 4> upper{};  ///< the same sides of the upper half
  int plate = -1;                        ///< wall index of the loading plate (-1: not yet added)
  double top = 0;                        ///< top of the upper side walls [m]
  double overlap = 0;                    ///< how far the x-side extensions reach past the plane [m]
};

/// Adds the floor and the eight side walls; the upper sides reach from
/// lower_height + gap to `top` [m]. Side walls and floor take `wall_friction`.
/// Once the lower half moves by d, the x sides of the two halves are offset,
/// and a pebble straddling the plane could slip an edge past the end of a
/// wall into space that no wall guards (walls push at the vertices over
/// them). Where that space is never valid, the walls reach past the plane by
/// `overlap` (use the largest particle size): the upper x = 0 side down (x < 0
/// is outside the box at any height), the lower x = L side up (x > L + d is
/// outside too). The y sides of both halves are coplanar and leave no hole.
/// Every wall is a solid `max_offset + 2 overlap` deep behind its face
/// (max_offset: the largest offset of the halves the test reaches, the
/// maximum shear displacement [m]); 0 for both: the walls' own rule, four
/// bounding radii of the body met. Where the halves no longer overlap, the
/// solids close the box at the plane: the lower x = 0 side's top lies under
/// 0 < x < u and the upper x = L side's underside over L < x < L + u, for any
/// offset u up to max_offset, whatever the size of the grain.
ShearBoxWalls add_shear_box(World& world, const ShearBox& box, double top, double wall_friction,
                            double overlap = 0, double max_offset = 0);

/// Top [m] of the upper side walls while the sample is made (placement,
/// growth, settling, loading): 1000 box heights above the placement column
/// `column` [m], far above anything a particle reaches. A side wall is a
/// one-sided rectangle that pushes only the vertices over it: a particle that
/// flies over its top and comes down across its plane (or that a later,
/// higher top covers) would be met metres deep, or leave the box. The shear
/// stage lowers the top to the loaded sample.
double preparation_wall_top(const ShearBox& box, double column);

/// Moves the top of the upper side walls to `top` [m] (between steps).
/// Throws std::runtime_error, changing nothing, where a raised top would put
/// a wall into a particle: a vertex (sphere, clump member: its point nearest
/// the wall) of a body whose centre is inside the box, behind a wall's plane
/// and over the part of the wall that the new top adds. The message names the
/// body, the wall and the depth.
void set_upper_wall_top(World& world, ShearBoxWalls& walls, const ShearBox& box, double top);

/// Adds the plate at height z [m], facing down, covering L x W, with `friction`.
void add_plate(World& world, ShearBoxWalls& walls, const ShearBox& box, double z, double friction);

/// The halves' offset u [m]: how far the lower half has moved along +x since
/// add_shear_box.
double box_offset(const World& world, const ShearBoxWalls& walls, const ShearBox& box);

/// Sets the velocity of the whole lower half [m/s].
void set_lower_box_velocity(World& world, const ShearBoxWalls& walls, const Vec3& v);

/// Forces of the last step that the particles exert on each part of the box [N].
struct BoxForces {
  Vec3 lower = Vec3::Zero();  ///< floor + lower sides
  Vec3 upper = Vec3::Zero();  ///< upper sides
  Vec3 plate = Vec3::Zero();
};
BoxForces box_forces(const World& world, const ShearBoxWalls& walls);

}  // namespace polydem
