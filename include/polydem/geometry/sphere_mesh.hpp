#pragma once
// A sphere as a convex polyhedron. The resolution is the speed/accuracy knob:
// contact detection pays per vertex, the volume error falls as 1/vertices.
#include <string>
#include <vector>

#include "polydem/geometry/types.hpp"

namespace polydem {

enum class SphereTessellation {
  icosphere,  ///< subdivided icosahedron: 10 * 4^level + 2 vertices
  fibonacci,  ///< golden-spiral points, any vertex count >= 4
};

/// How the polyhedron relates to the sphere of radius R it stands for.
enum class SphereFit {
  inscribed,      ///< vertices on the sphere (polyhedron inside it)
  circumscribed,  ///< every face tangent to or outside the sphere (sphere inside)
  equal_volume,   ///< scaled so that the polyhedron's volume equals 4/3 pi R^3
};

struct SphereSpec {
  SphereTessellation tessellation = SphereTessellation::icosphere;
  /// icosphere: subdivision level (0 -> 12, 1 -> 42, 2 -> 162, 3 -> 642 vertices).
  /// fibonacci: number of vertices.
  int resolution = 2;
  SphereFit fit = SphereFit::inscribed;
};

/// Vertices of the unit-radius tessellation before fitting (on the unit sphere).
std::vector<Vec3> unit_sphere_points(const SphereSpec& spec);

/// Vertices of the sphere polyhedron of radius `radius` centred at the origin,
/// scaled according to spec.fit. Deterministic for a given spec.
std::vector<Vec3> sphere_points(const SphereSpec& spec, double radius);

/// Number of vertices the spec produces.
int sphere_vertex_count(const SphereSpec& spec);

SphereTessellation parse_tessellation(const std::string& name);  ///< "icosphere" | "fibonacci"
SphereFit parse_fit(const std::string& name);  ///< "inscribed" | "circumscribed" | "equal-volume"
std::string to_string(SphereTessellation t);
std::string to_string(SphereFit f);

}  // namespace polydem
