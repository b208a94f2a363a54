#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>

#include "library_json.hpp"
#include "polydem/io/library.hpp"

namespace polydem {

using nlohmann::json;

namespace {

/// Where in the file a value is: "<file>: particle 7: vertices[3][1]".
struct Where {
  const std::string& file;
  long particle = -1;

  [[noreturn]] void fail(const std::string& key, const std::string& what) const {
    std::ostringstream os;
    os << file << ": ";
    if (particle >= 0) os << "particle " << particle << ": ";
    if (!key.empty()) os << key << ": ";
    os << what;
    throw LibraryError(os.str());
  }

  const json& at(const json& obj, const std::string& key) const {
    if (!obj.is_object()) fail("", "expected a JSON object");
    const auto it = obj.find(key);
    if (it == obj.end()) fail(key, "missing");
    return *it;
  }

  double finite(const json& v, const std::string& key) const {
    if (!v.is_number()) fail(key, std::string("expected a finite number, got ") + (v.is_null() ? "null (NaN or infinity)" : v.type_name()));
    const double x = v.get<double>();
    if (!std::isfinite(x)) fail(key, "expected a finite number");
    return x;
  }
  double number(const json& obj, const char* key, bool positive = false) const {
    const double x = finite(at(obj, key), key);
    if (positive && !(x > 0)) fail(key, "expected a positive number, got " + std::to_string(x));
    return x;
  }
  long long integer(const json& obj, const char* key) const {
    const json& v = at(obj, key);
    if (!v.is_number_integer()) fail(key, "expected an integer");
    return v.get<long long>();
  }
  std::uint64_t unsigned_integer(const json& obj, const char* key) const {
    const json& v = at(obj, key);
    if (!v.is_number_unsigned() && !(v.is_number_integer() && v.get<long long>() >= 0))
      fail(key, "expected a non-negative integer");
    return v.get<std::uint64_t>();
  }
  std::string string(const json& obj, const char* key) const {
    const json& v = at(obj, key);
    if (!v.is_string()) fail(key, "expected a string");
    return v.get<std::string>();
  }
  /// The enumerator named by the string at `key`, from its table.
  template <class E, std::size_t N>
  E choice(const json& obj, const char* key, const std::array<EnumName<E>, N>& table, const char* what) const {
    const std::string text = string(obj, key);
    try {
      return parse_enum(table, what, text);
    } catch (const std::invalid_argument& e) {
      fail(key, e.what());
    }
  }
  bool boolean(const json& obj, const char* key) const {
    const json& v = at(obj, key);
    if (!v.is_boolean()) fail(key, "expected true or false");
    return v.get<bool>();
  }
  const json& array(const json& obj, const char* key) const {
    const json& v = at(obj, key);
    if (!v.is_array()) fail(key, "expected an array");
    return v;
  }
  std::vector<double> numbers(const json& obj, const char* key) const {
    std::vector<double> out;
    const json& a = array(obj, key);
    for (std::size_t i = 0; i < a.size(); ++i) out.push_back(finite(a[i], std::string(key) + "[" + std::to_string(i) + "]"));
    return out;
  }
  /// An array of exactly n numbers at `v`.
  std::vector<double> tuple(const json& v, const std::string& key, std::size_t n) const {
    if (!v.is_array() || v.size() != n) fail(key, "expected an array of " + std::to_string(n) + " numbers");
    std::vector<double> out(n);
    for (std::size_t i = 0; i < n; ++i) out[i] = finite(v[i], key + "[" + std::to_string(i) + "]");
    return out;
  }
  Vec3 vec3(const json& v, const std::string& key) const {
    const auto t = tuple(v, key, 3);
    return {t[0], t[1], t[2]};
  }
};

LibraryParameters read_parameters(const json& j, const Where& w, long long version) {
  LibraryParameters p;
  p.generator = w.string(j, "generator");
  p.gradation_source = w.string(j, "gradation_source");
  p.gradation_name = w.string(j, "gradation_name");
  p.curve_sizes = w.numbers(j, "curve_sizes");
  p.curve_passing = w.numbers(j, "curve_passing");
  p.min_size = w.number(j, "min_size");
  p.fines = w.choice(j, "fines", kFineTreatmentNames, "fine treatment");
  p.size_divisor = w.number(j, "size_divisor");
  p.fine_fraction = w.number(j, "fine_fraction");
  p.plane_count = static_cast<int>(w.integer(j, "plane_count"));
  p.zeta_set = w.numbers(j, "zeta_set");
  p.l_min = w.number(j, "l_min");
  p.normals = w.choice(j, "normals", kNormalSchemeNames, "normal scheme");
  p.tessellation = w.choice(j, "tessellation", kSphereTessellationNames, "sphere tessellation");
  p.resolution = static_cast<int>(w.integer(j, "resolution"));
  p.fit = w.choice(j, "fit", kSphereFitNames, "sphere fit");
  p.grid_bits = static_cast<int>(w.integer(j, "grid_bits"));
  p.density = w.number(j, "density", true);
  p.seed = w.unsigned_integer(j, "seed");
  p.size_by = w.choice(j, "size_by", kSizeByNames, "size convention");
  p.correction = w.choice(j, "correction", kCorrectionNames, "correction");
  p.within_class = w.choice(j, "within_class", kWithinClassNames, "within-class distribution");
  p.clump_spheres = static_cast<int>(w.integer(j, "clump_spheres"));
  p.target_mass = w.number(j, "target_mass");
  p.solid_volume = w.number(j, "solid_volume");
  p.box = w.numbers(j, "box");
  p.porosity = w.number(j, "porosity");
  p.paper_factor = w.number(j, "paper_factor");
  p.paper_p = w.number(j, "paper_p");
  if (version == 1) {
    // A fixed 200 in every version-1 file; it described no search.
    if (w.integer(j, "sieve_directions") != kVersion1SieveDirections)
      w.fail("sieve_directions", "expected " + std::to_string(kVersion1SieveDirections) + " in a version 1 library");
  } else {
    p.sieve_rel_tol = w.number(j, "sieve_rel_tol");
    if (!(p.sieve_rel_tol > 0 && p.sieve_rel_tol < 0.5))
      w.fail("sieve_rel_tol", "expected a relative tolerance in (0, 0.5)");
  }
  return p;
}

void read_shape(const json& j, LibraryParticle& q, const Where& w) {
  const json& verts = w.array(j, "vertices");
  if (verts.size() < 4) w.fail("vertices", "expected at least 4 vertices, got " + std::to_string(verts.size()));
  for (std::size_t i = 0; i < verts.size(); ++i)
    q.shape.vertices.push_back(w.vec3(verts[i], "vertices[" + std::to_string(i) + "]"));
  const json& faces = w.array(j, "faces");
  if (faces.size() < 4) w.fail("faces", "expected at least 4 faces, got " + std::to_string(faces.size()));
  q.shape.face_offsets.assign(1, 0);
  for (std::size_t f = 0; f < faces.size(); ++f) {
    const std::string key = "faces[" + std::to_string(f) + "]";
    if (!faces[f].is_array() || faces[f].size() < 3) w.fail(key, "expected an array of at least 3 vertex indices");
    for (const json& v : faces[f]) {
      if (!v.is_number_unsigned() && !(v.is_number_integer() && v.get<long long>() >= 0))
        w.fail(key, "expected vertex indices (non-negative integers)");
      const std::uint64_t idx = v.get<std::uint64_t>();
      if (idx >= q.shape.vertices.size())
        w.fail(key, "vertex index " + std::to_string(idx) + " out of range (" + std::to_string(q.shape.vertices.size()) + " vertices)");
      q.shape.face_vertices.push_back(static_cast<std::uint32_t>(idx));
    }
    q.shape.face_offsets.push_back(static_cast<std::uint32_t>(q.shape.face_vertices.size()));
  }
  q.shape.finalize();
  const double v = q.shape.volume();
  if (!(v > 0)) {
    std::ostringstream os;
    os << "the faces are oriented inward (signed volume " << v << " m^3; expected outward faces, CCW seen from outside)";
    w.fail("", os.str());
  }
  std::string why;
  if (!q.shape.is_valid(&why)) w.fail("", "invalid polyhedron: " + why);
  if (std::abs(v - q.volume) > 1e-7 * q.volume) {
    std::ostringstream os;
    os.precision(17);
    os << "stored volume " << q.volume << " m^3 differs from the volume of its faces " << v << " m^3";
    w.fail("volume", os.str());
  }
}

LibraryParticle read_particle(const json& j, Representation rep, std::size_t n_classes, const Where& w) {
  LibraryParticle q;
  const long long id = w.integer(j, "id");
  if (id != w.particle) w.fail("id", "expected " + std::to_string(w.particle) + " (particles are stored in id order)");
  q.id = static_cast<std::uint32_t>(id);
  const long long cls = w.integer(j, "class");
  if (cls < 0 || static_cast<std::size_t>(cls) >= n_classes)
    w.fail("class", "size class " + std::to_string(cls) + " out of range (" + std::to_string(n_classes) + " classes)");
  q.size_class = static_cast<int>(cls);
  q.seed = w.unsigned_integer(j, "seed");
  q.drawn_size = w.number(j, "drawn_size", true);
  q.radius = w.number(j, "radius", true);
  q.volume = w.number(j, "volume", true);
  q.mass = w.number(j, "mass", true);
  q.centroid = w.vec3(w.at(j, "centroid"), "centroid");
  q.principal_moments = w.vec3(w.at(j, "principal_moments"), "principal_moments");
  const json& axes = w.at(j, "principal_axes");
  if (!axes.is_array() || axes.size() != 3) w.fail("principal_axes", "expected 3 rows of 3 numbers");
  for (int r = 0; r < 3; ++r) q.principal_axes.row(r) = w.vec3(axes[r], "principal_axes[" + std::to_string(r) + "]").transpose();
  const json& d = w.at(j, "descriptors");
  q.descriptors.volume = w.number(d, "volume");
  q.descriptors.surface_area = w.number(d, "surface_area");
  q.descriptors.equivalent_diameter = w.number(d, "equivalent_diameter");
  q.descriptors.sieve_size = w.number(d, "sieve_size");
  const Vec3 box = w.vec3(w.at(d, "box"), "descriptors.box");
  q.descriptors.box.long_dim = box[0], q.descriptors.box.intermediate_dim = box[1], q.descriptors.box.short_dim = box[2];
  q.descriptors.sphericity = w.number(d, "sphericity");
  const std::string in_descriptors = w.file + ": particle " + std::to_string(w.particle) + ": descriptors";
  q.descriptors.zingg = Where{in_descriptors}.choice(d, "zingg", kZinggClassNames, "Zingg class");
  q.descriptors.needle = w.boolean(d, "needle");
  q.descriptors.flaky = w.boolean(d, "flaky");
  if (rep == Representation::sphere) {
    const double ball = 4.0 / 3.0 * std::numbers::pi * q.radius * q.radius * q.radius;
    if (std::abs(ball - q.volume) > 1e-12 * ball) w.fail("volume", "a sphere's volume must be 4/3 pi radius^3");
    return q;
  }
  q.effective_cuts = static_cast<int>(w.integer(j, "effective_cuts"));
  q.uncut_volume = w.number(j, "uncut_volume");
  q.curved_volume = w.number(j, "curved_volume");
  q.ball_volume = w.number(j, "ball_volume");
  const json& planes = w.array(j, "planes");
  for (std::size_t i = 0; i < planes.size(); ++i) {
    const auto t = w.tuple(planes[i], "planes[" + std::to_string(i) + "]", 4);
    q.planes.push_back({Vec3(t[0], t[1], t[2]), t[3]});
  }
  read_shape(j, q, w);
  if (rep == Representation::clump) {
    const json& members = w.array(j, "clump");
    if (members.empty()) w.fail("clump", "expected at least one clump sphere");
    for (std::size_t i = 0; i < members.size(); ++i) {
      const std::string key = "clump[" + std::to_string(i) + "]";
      const auto t = w.tuple(members[i], key, 4);
      const ClumpSphere s{Vec3(t[0], t[1], t[2]), t[3]};
      if (!(s.radius > 0)) w.fail(key, "expected a positive radius");
      for (const Plane& p : q.shape.face_planes)
        if (p.signed_distance(s.centre) > 1e-9 * q.shape.bounding_radius) w.fail(key, "sphere centre lies outside the polyhedron");
      q.clump.push_back(s);
    }
    q.clump_coverage = w.number(j, "clump_coverage");
  }
  return q;
}


/// The checks and the conversion, whatever the encoding.
ParticleLibrary read_document(const json& doc, const std::string& name) {
  const Where top{name};
  if (!doc.is_object()) top.fail("", "expected a JSON object at the top level");
  const auto fmt = doc.find("format");
  if (fmt == doc.end() || !fmt->is_string() || fmt->get<std::string>() != kLibraryFormat)
    top.fail("format", std::string("not a polydem particle library (expected format \"") + kLibraryFormat + "\")");
  ParticleLibrary lib;
  const long long version = top.integer(doc, "version");
  if (version < kOldestLibraryVersion || version > kLibraryVersion)
    top.fail("version", "library version " + std::to_string(version) + " is not supported (this build reads versions " +
                            std::to_string(kOldestLibraryVersion) + " to " + std::to_string(kLibraryVersion) + ")");
  lib.version = static_cast<int>(version);
  lib.representation = top.choice(doc, "representation", kRepresentationNames, "representation");
  lib.summary = top.string(doc, "summary");
  lib.parameters = read_parameters(top.at(doc, "parameters"), Where{name + ": parameters"}, version);
  const json& classes = top.array(doc, "classes");
  for (std::size_t i = 0; i < classes.size(); ++i) {
    const Where w{name + ": classes[" + std::to_string(i) + "]"};
    LibraryClass c;
    c.upper = w.number(classes[i], "upper", true);
    c.lower = w.number(classes[i], "lower", true);
    c.fraction = w.number(classes[i], "fraction");
    c.target_mass = w.number(classes[i], "target_mass");
    c.achieved_mass = w.number(classes[i], "achieved_mass");
    c.count = static_cast<std::uint32_t>(w.unsigned_integer(classes[i], "count"));
    if (!(c.lower < c.upper)) w.fail("lower", "expected lower < upper");
    lib.classes.push_back(c);
  }
  const json& particles = top.array(doc, "particles");
  lib.particles.reserve(particles.size());
  for (std::size_t i = 0; i < particles.size(); ++i)
    lib.particles.push_back(read_particle(particles[i], lib.representation, lib.classes.size(), Where{name, static_cast<long>(i)}));
  return lib;
}

/// Nesting the schema never exceeds (top -> particles -> particle -> vertices
/// -> vertex is 5 levels); the CBOR decoder recurses per level, so a file of
/// deeply nested arrays would otherwise overflow the stack.
constexpr int kMaxCborDepth = 32;

/// nlohmann's DOM builder behind a depth check: throws LibraryError on the
/// first array or map deeper than kMaxCborDepth, which stops the recursion.
class DepthLimitedDom {
 public:
  DepthLimitedDom(json& result, const std::string& name) : dom_(result, true), name_(name) {}
  bool null() { return dom_.null(); }
  bool boolean(bool v) { return dom_.boolean(v); }
  bool number_integer(json::number_integer_t v) { return dom_.number_integer(v); }
  bool number_unsigned(json::number_unsigned_t v) { return dom_.number_unsigned(v); }
  bool number_float(json::number_float_t v, const json::string_t& s) { return dom_.number_float(v, s); }
  bool string(json::string_t& v) { return dom_.string(v); }
  bool binary(json::binary_t& v) { return dom_.binary(v); }
  bool start_object(std::size_t n) { return deeper() && dom_.start_object(n); }
  bool key(json::string_t& v) { return dom_.key(v); }
  bool end_object() { --depth_; return dom_.end_object(); }
  bool start_array(std::size_t n) { return deeper() && dom_.start_array(n); }
  bool end_array() { --depth_; return dom_.end_array(); }
  template <class E>
  bool parse_error(std::size_t pos, const std::string& token, const E& e) { return dom_.parse_error(pos, token, e); }

 private:
  bool deeper() {
    if (++depth_ > kMaxCborDepth)
      throw LibraryError(name_ + ": not valid CBOR (truncated or corrupt file): arrays or maps nested deeper than " +
                         std::to_string(kMaxCborDepth) + " levels");
    return true;
  }
  nlohmann::detail::json_sax_dom_parser<json> dom_;
  const std::string& name_;
  int depth_ = 0;
};

}  // namespace

ParticleLibrary read_library(std::istream& in, const std::string& name) {
  return read_library(in, name, LibraryEncoding::json);
}

ParticleLibrary read_library(std::istream& in, const std::string& name, LibraryEncoding encoding) {
  const char* what_kind = encoding == LibraryEncoding::cbor ? "CBOR" : "JSON";
  json doc;
  try {
    if (encoding == LibraryEncoding::cbor) {
      DepthLimitedDom dom(doc, name);
      json::sax_parse(in, &dom, json::input_format_t::cbor);
    } else {
      doc = json::parse(in);
    }
  } catch (const json::exception& e) {  // parse_error, and out_of_range for bad CBOR lengths
    std::string what = e.what();
    const auto pos = what.find("parse error");
    throw LibraryError(name + ": not valid " + what_kind + " (truncated or corrupt file): " +
                       (pos == std::string::npos ? what : what.substr(pos)));
  }
  return read_document(doc, name);
}

ParticleLibrary read_library_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw LibraryError(path + ": cannot open the library file");
  return read_library(in, path, library_encoding_for(path));
}

}  // namespace polydem
