#pragma once
// A particle library: the particles polygen made, with everything needed to
// use them (geometry, exact mass properties, descriptors, size class) and to
// make them again (parameters and seeds). A domain object: reading and
// writing it is io's business (io/library.hpp, docs/library-format.md).
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "polydem/geometry/convex_shape.hpp"
#include "polydem/geometry/cutting_planes.hpp"
#include "polydem/geometry/descriptors.hpp"
#include "polydem/geometry/sphere_mesh.hpp"
#include "polydem/gradation/clump_fit.hpp"
#include "polydem/gradation/conventions.hpp"
#include "polydem/gradation/modelled.hpp"
#include "polydem/gradation/size_draw.hpp"
#include "polydem/util/enum_names.hpp"

namespace polydem {

/// Schema version of ParticleLibrary (the file format carries it). Version 2
/// records the sieve search's certified tolerance (sieve_rel_tol); version 1
/// stored `sieve_directions` = 200, the sample count of an earlier local
/// search, which says nothing about the certified one.
/// Readers accept kOldestLibraryVersion .. kLibraryVersion; a library is
/// written in its own version.
inline constexpr int kLibraryVersion = 2;
inline constexpr int kOldestLibraryVersion = 1;
/// What every version-1 file holds in `sieve_directions` (written back as is).
inline constexpr int kVersion1SieveDirections = 200;

enum class Representation {
  polyhedron,  ///< cut-sphere polyhedra
  sphere,      ///< uncut spheres (the paper's first model)
  clump,       ///< each polyhedron with a multi-sphere clump approximating it
};
inline constexpr std::array<EnumName<Representation>, 3> kRepresentationNames{{
    {Representation::polyhedron, "polyhedron"}, {Representation::sphere, "sphere"}, {Representation::clump, "clump"}}};
inline Representation parse_representation(const std::string& name) {
  return parse_enum(kRepresentationNames, "representation", name);
}
inline std::string to_string(Representation r) { return enum_name(kRepresentationNames, r); }

struct LibraryParticle {
  std::uint32_t id = 0;        ///< index in the library
  int size_class = 0;          ///< index into ParticleLibrary::classes
  std::uint64_t seed = 0;      ///< planes come from Random(seed) (ParticleFactory::make)
  double drawn_size = 0;       ///< size drawn in its class [m]: sieve size or sphere diameter (parameters.size_by)
  double radius = 0;           ///< radius of the sphere before cutting [m]
  double volume = 0;           ///< exact volume [m^3]
  double mass = 0;             ///< density * volume [kg]
  Vec3 centroid = Vec3::Zero();           ///< in the construction frame (sphere centre at the origin) [m]
  Vec3 principal_moments = Vec3::Zero();  ///< ascending, per unit density [m^5]
  Mat3 principal_axes = Mat3::Identity(); ///< columns: principal axes in the construction frame
  /// Vertices and faces in the principal frame (centroid at the origin, principal
  /// axes along x, y, z) [m]; empty for spheres. Faces CCW seen from outside.
  ConvexShape shape;
  std::vector<CuttingPlane> planes;  ///< as drawn (unit normals, zeta); empty for spheres
  int effective_cuts = 0;            ///< planes that removed material
  double uncut_volume = 0;   ///< exact volume of the uncut sphere polyhedron [m^3]
  double curved_volume = 0;  ///< the ball cut by the same planes [m^3]
  double ball_volume = 0;    ///< 4/3 pi R^3 [m^3]
  /// Descriptors of the shape (box axes are not stored: identity after loading).
  ShapeDescriptors descriptors;
  std::vector<ClumpSphere> clump;  ///< clump members in the principal frame (clump representation)
  double clump_coverage = 0;       ///< share of the polyhedron covered by the clump
};

struct LibraryClass {
  double upper = 0, lower = 0;  ///< class bounds [m]: sizes in [lower, upper)
  double fraction = 0;          ///< share of the library's target mass
  double target_mass = 0;       ///< [kg]
  double achieved_mass = 0;     ///< sum of the masses of the class's particles [kg]
  std::uint32_t count = 0;      ///< particles in the class
};

/// What made the library (enough to make it again with the same build). The
/// file stores each enum by its table name (kFineTreatmentNames, ...).
struct LibraryParameters {
  std::string generator;           ///< e.g. "polygen 0.1.0"
  std::string gradation_source;    ///< the gradation file as given
  std::string gradation_name;
  std::vector<double> curve_sizes;    ///< the input curve [m], largest first
  std::vector<double> curve_passing;  ///< [%]
  double min_size = 0;             ///< smallest modelled size [m] (after scaling)
  FineTreatment fines = FineTreatment::scalp;
  double size_divisor = 1;         ///< k of the similar gradation (1 unless scale)
  double fine_fraction = 0;        ///< share of the curve's mass below the cut-off
  int plane_count = 0;
  std::vector<double> zeta_set;    ///< empty: Eq. 3 with l_min
  double l_min = 0;
  NormalScheme normals = NormalScheme::eq4;
  SphereTessellation tessellation = SphereTessellation::icosphere;
  int resolution = 0;
  SphereFit fit = SphereFit::inscribed;
  int grid_bits = 0;
  double density = 0;              ///< [kg/m^3]
  std::uint64_t seed = 0;
  SizeBy size_by = SizeBy::sieve;
  Correction correction = Correction::exact;
  WithinClass within_class = WithinClass::log_uniform;
  int clump_spheres = 0;
  double target_mass = 0;          ///< [kg]
  double solid_volume = 0;         ///< [m^3]
  std::vector<double> box;         ///< box sides [m] (empty if the target was a mass)
  double porosity = -1;            ///< -1 if the target was a mass
  double paper_factor = 0;         ///< Eq. 13 factor
  double paper_p = 0;              ///< the paper's removed fraction P
  /// Relative tolerance of the certified sieve-size search that measured the
  /// sieve sizes (geometry's kSieveRelTol): each is within it of the global
  /// minimum. 0 for a version-1 library (not recorded).
  double sieve_rel_tol = 0;
};

struct ParticleLibrary {
  int version = kLibraryVersion;
  Representation representation = Representation::polyhedron;
  LibraryParameters parameters;
  std::string summary;  ///< what was done, in words
  std::vector<LibraryClass> classes;
  std::vector<LibraryParticle> particles;
};

}  // namespace polydem
