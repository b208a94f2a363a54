#pragma once
// ParaView view of a particle library.
#include <string>

#include "polydem/io/library.hpp"

namespace polydem {

/// Writes the library as VTK XML PolyData (.vtp), atomically: the particles
/// (principal frame) laid out on a square grid in the z = 0 plane with pitch
/// 1.15 x the largest particle diameter, ordered by id. Polyhedra are written
/// as polygons; spheres and clump members as level-2 icospheres. Cell data:
/// particle_id, size_class, volume [m^3], sieve_size [m], part (0: polyhedron
/// or sphere, 1: clump member). Throws std::runtime_error if writing fails.
void write_library_vtp(const ParticleLibrary& lib, const std::string& path);

}  // namespace polydem
