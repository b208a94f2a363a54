#include <cctype>
#include <ostream>

#include "library_json.hpp"
#include "polydem/io/atomic_file.hpp"
#include "polydem/io/library.hpp"

namespace polydem {

using detail::ojson;

namespace {

ojson vec(const Vec3& v) { return ojson::array({v.x(), v.y(), v.z()}); }

ojson mat_rows(const Mat3& m) {
  ojson rows = ojson::array();
  for (int r = 0; r < 3; ++r) rows.push_back(ojson::array({m(r, 0), m(r, 1), m(r, 2)}));
  return rows;
}

ojson parameters_json(const LibraryParameters& p, int version) {
  ojson j;
  j["generator"] = p.generator;
  j["gradation_source"] = p.gradation_source;
  j["gradation_name"] = p.gradation_name;
  j["curve_sizes"] = p.curve_sizes;
  j["curve_passing"] = p.curve_passing;
  j["min_size"] = p.min_size;
  j["fines"] = to_string(p.fines);
  j["size_divisor"] = p.size_divisor;
  j["fine_fraction"] = p.fine_fraction;
  j["plane_count"] = p.plane_count;
  j["zeta_set"] = p.zeta_set;
  j["l_min"] = p.l_min;
  j["normals"] = to_string(p.normals);
  j["tessellation"] = to_string(p.tessellation);
  j["resolution"] = p.resolution;
  j["fit"] = to_string(p.fit);
  j["grid_bits"] = p.grid_bits;
  j["density"] = p.density;
  j["seed"] = p.seed;
  j["size_by"] = to_string(p.size_by);
  j["correction"] = to_string(p.correction);
  j["within_class"] = to_string(p.within_class);
  j["clump_spheres"] = p.clump_spheres;
  j["target_mass"] = p.target_mass;
  j["solid_volume"] = p.solid_volume;
  j["box"] = p.box;
  j["porosity"] = p.porosity;
  j["paper_factor"] = p.paper_factor;
  j["paper_p"] = p.paper_p;
  if (version == 1) j["sieve_directions"] = kVersion1SieveDirections;
  else j["sieve_rel_tol"] = p.sieve_rel_tol;
  return j;
}

ojson particle_json(const LibraryParticle& q, Representation rep) {
  ojson j;
  j["id"] = q.id;
  j["class"] = q.size_class;
  j["seed"] = q.seed;
  j["drawn_size"] = q.drawn_size;
  j["radius"] = q.radius;
  j["volume"] = q.volume;
  j["mass"] = q.mass;
  j["centroid"] = vec(q.centroid);
  j["principal_moments"] = vec(q.principal_moments);
  j["principal_axes"] = mat_rows(q.principal_axes);
  const ShapeDescriptors& d = q.descriptors;
  j["descriptors"] = {{"volume", d.volume},
                      {"surface_area", d.surface_area},
                      {"equivalent_diameter", d.equivalent_diameter},
                      {"sieve_size", d.sieve_size},
                      {"box", {d.box.long_dim, d.box.intermediate_dim, d.box.short_dim}},
                      {"sphericity", d.sphericity},
                      {"zingg", to_string(d.zingg)},
                      {"needle", d.needle},
                      {"flaky", d.flaky}};
  if (rep != Representation::sphere) {
    j["effective_cuts"] = q.effective_cuts;
    j["uncut_volume"] = q.uncut_volume;
    j["curved_volume"] = q.curved_volume;
    j["ball_volume"] = q.ball_volume;
    ojson planes = ojson::array();
    for (const CuttingPlane& c : q.planes) planes.push_back({c.normal.x(), c.normal.y(), c.normal.z(), c.zeta});
    j["planes"] = planes;
    ojson verts = ojson::array();
    for (const Vec3& v : q.shape.vertices) verts.push_back(vec(v));
    j["vertices"] = verts;
    ojson faces = ojson::array();
    for (std::size_t f = 0; f < q.shape.face_count(); ++f) {
      ojson face = ojson::array();
      for (std::uint32_t v : q.shape.face(f)) face.push_back(v);
      faces.push_back(face);
    }
    j["faces"] = faces;
  }
  if (rep == Representation::clump) {
    ojson members = ojson::array();
    for (const ClumpSphere& s : q.clump) members.push_back({s.centre.x(), s.centre.y(), s.centre.z(), s.radius});
    j["clump"] = members;
    j["clump_coverage"] = q.clump_coverage;
  }
  return j;
}

ojson units_json() {
  return {{"length", "m"},
          {"mass", "kg"},
          {"volume", "m^3"},
          {"density", "kg/m^3"},
          {"principal_moments", "m^5 per unit density (times density: kg m^2)"}};
}

ojson classes_json(const ParticleLibrary& lib) {
  ojson classes = ojson::array();
  for (const LibraryClass& c : lib.classes)
    classes.push_back({{"upper", c.upper},
                       {"lower", c.lower},
                       {"fraction", c.fraction},
                       {"target_mass", c.target_mass},
                       {"achieved_mass", c.achieved_mass},
                       {"count", c.count}});
  return classes;
}

}  // namespace

LibraryEncoding library_encoding_for(const std::string& path) {
  const std::string ext = ".cbor";
  if (path.size() < ext.size()) return LibraryEncoding::json;
  std::string tail = path.substr(path.size() - ext.size());
  for (char& c : tail) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return tail == ext ? LibraryEncoding::cbor : LibraryEncoding::json;
}

void write_library(const ParticleLibrary& lib, std::ostream& out, LibraryEncoding encoding) {
  if (encoding == LibraryEncoding::json) return write_library(lib, out);
  ojson doc = ojson::object();
  doc["format"] = kLibraryFormat;
  doc["version"] = lib.version;
  doc["representation"] = to_string(lib.representation);
  doc["units"] = units_json();
  doc["summary"] = lib.summary;
  doc["parameters"] = parameters_json(lib.parameters, lib.version);
  doc["classes"] = classes_json(lib);
  ojson particles = ojson::array();
  for (const LibraryParticle& q : lib.particles) particles.push_back(particle_json(q, lib.representation));
  doc["particles"] = std::move(particles);
  ojson::to_cbor(doc, out);
}

void write_library(const ParticleLibrary& lib, std::ostream& out) {
  auto field = [&](const char* key, const ojson& value) { out << ojson(key).dump() << ": " << value.dump() << ",\n"; };
  out << "{\n";
  field("format", kLibraryFormat);
  field("version", lib.version);
  field("representation", to_string(lib.representation));
  field("units", units_json());
  field("summary", lib.summary);
  field("parameters", parameters_json(lib.parameters, lib.version));
  field("classes", classes_json(lib));
  out << "\"particles\": [";
  for (std::size_t i = 0; i < lib.particles.size(); ++i)
    out << (i ? ",\n" : "\n") << particle_json(lib.particles[i], lib.representation).dump();
  out << "\n]\n}\n";
}

void write_library_file(const ParticleLibrary& lib, const std::string& path) {
  AtomicFile file(path);
  write_library(lib, file.stream(), library_encoding_for(path));
  file.commit();
}

}  // namespace polydem
