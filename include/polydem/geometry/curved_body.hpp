#pragma once
// The true curved body: a ball of radius R intersected with half-spaces
// n_k . x <= d_k (d_k >= 0, so the centre is inside), with the spherical
// surface kept. Its volume is what the paper reasons about.
#include <span>

#include "polydem/geometry/cutting_planes.hpp"
#include "polydem/geometry/types.hpp"

namespace polydem {

/// Volume of a spherical cap of height h of a ball of radius R: pi h^2 (3R - h) / 3.
double spherical_cap_volume(double radius, double height);

/// Volume of {|x| <= R} intersected with {planes[k].normal . x <= planes[k].offset}.
/// Normals must be unit; offsets >= 0. Computed by slicing: the area of each
/// slice (disc cut by lines) is closed-form, and the integral over the slice
/// height uses tanh-sinh quadrature between the heights where the slice
/// topology changes. Relative accuracy ~1e-13.
double curved_body_volume(double radius, std::span<const Plane> planes);

/// Area of the disc of radius r centred at the origin of the plane intersected
/// with the half-planes a_k . (x, y) <= b_k (a_k need not be unit).
double disc_halfplanes_area(double r, std::span<const Eigen::Vector3d> lines);

}  // namespace polydem
