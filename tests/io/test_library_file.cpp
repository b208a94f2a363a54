// The library file: exact round trip of every stored number, and rejection of
// corrupt files with messages naming the file, the particle and the problem.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <functional>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>

#include "fixtures.hpp"
#include "polydem/geometry/descriptors.hpp"
#include "polydem/io/library.hpp"

using namespace polydem;
using nlohmann::json;

namespace {

bool same(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

#define EXPECT_SAME(a, b) EXPECT_TRUE(same((a), (b))) << #a << ": " << (a) << " vs " << (b)

void expect_same_vec(const Vec3& a, const Vec3& b) {
  for (int i = 0; i < 3; ++i) EXPECT_SAME(a[i], b[i]);
}

void expect_same_vector(const std::vector<double>& a, const std::vector<double>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_SAME(a[i], b[i]);
}

void expect_identical(const ParticleLibrary& a, const ParticleLibrary& b) {
  EXPECT_EQ(a.version, b.version);
  EXPECT_EQ(a.representation, b.representation);
  EXPECT_EQ(a.summary, b.summary);
  const LibraryParameters &p = a.parameters, &q = b.parameters;
  EXPECT_EQ(p.generator, q.generator);
  EXPECT_EQ(p.gradation_source, q.gradation_source);
  EXPECT_EQ(p.gradation_name, q.gradation_name);
  expect_same_vector(p.curve_sizes, q.curve_sizes);
  expect_same_vector(p.curve_passing, q.curve_passing);
  EXPECT_SAME(p.min_size, q.min_size);
  EXPECT_EQ(p.fines, q.fines);
  EXPECT_SAME(p.size_divisor, q.size_divisor);
  EXPECT_SAME(p.fine_fraction, q.fine_fraction);
  EXPECT_EQ(p.plane_count, q.plane_count);
  expect_same_vector(p.zeta_set, q.zeta_set);
  EXPECT_SAME(p.l_min, q.l_min);
  EXPECT_EQ(p.normals, q.normals);
  EXPECT_EQ(p.tessellation, q.tessellation);
  EXPECT_EQ(p.resolution, q.resolution);
  EXPECT_EQ(p.fit, q.fit);
  EXPECT_EQ(p.grid_bits, q.grid_bits);
  EXPECT_SAME(p.density, q.density);
  EXPECT_EQ(p.seed, q.seed);
  EXPECT_EQ(p.size_by, q.size_by);
  EXPECT_EQ(p.correction, q.correction);
  EXPECT_EQ(p.within_class, q.within_class);
  EXPECT_EQ(p.clump_spheres, q.clump_spheres);
  EXPECT_SAME(p.target_mass, q.target_mass);
  EXPECT_SAME(p.solid_volume, q.solid_volume);
  expect_same_vector(p.box, q.box);
  EXPECT_SAME(p.porosity, q.porosity);
  EXPECT_SAME(p.paper_factor, q.paper_factor);
  EXPECT_SAME(p.paper_p, q.paper_p);
  EXPECT_SAME(p.sieve_rel_tol, q.sieve_rel_tol);
  ASSERT_EQ(a.classes.size(), b.classes.size());
  for (std::size_t c = 0; c < a.classes.size(); ++c) {
    EXPECT_SAME(a.classes[c].upper, b.classes[c].upper);
    EXPECT_SAME(a.classes[c].lower, b.classes[c].lower);
    EXPECT_SAME(a.classes[c].fraction, b.classes[c].fraction);
    EXPECT_SAME(a.classes[c].target_mass, b.classes[c].target_mass);
    EXPECT_SAME(a.classes[c].achieved_mass, b.classes[c].achieved_mass);
    EXPECT_EQ(a.classes[c].count, b.classes[c].count);
  }
  ASSERT_EQ(a.particles.size(), b.particles.size());
  for (std::size_t i = 0; i < a.particles.size(); ++i) {
    SCOPED_TRACE("particle " + std::to_string(i));
    const LibraryParticle &x = a.particles[i], &y = b.particles[i];
    EXPECT_EQ(x.id, y.id);
    EXPECT_EQ(x.size_class, y.size_class);
    EXPECT_EQ(x.seed, y.seed);
    EXPECT_SAME(x.drawn_size, y.drawn_size);
    EXPECT_SAME(x.radius, y.radius);
    EXPECT_SAME(x.volume, y.volume);
    EXPECT_SAME(x.mass, y.mass);
    expect_same_vec(x.centroid, y.centroid);
    expect_same_vec(x.principal_moments, y.principal_moments);
    for (int r = 0; r < 3; ++r) expect_same_vec(x.principal_axes.row(r).transpose(), y.principal_axes.row(r).transpose());
    ASSERT_EQ(x.shape.vertices.size(), y.shape.vertices.size());
    for (std::size_t v = 0; v < x.shape.vertices.size(); ++v) expect_same_vec(x.shape.vertices[v], y.shape.vertices[v]);
    EXPECT_EQ(x.shape.face_offsets, y.shape.face_offsets);
    EXPECT_EQ(x.shape.face_vertices, y.shape.face_vertices);
    ASSERT_EQ(x.planes.size(), y.planes.size());
    for (std::size_t k = 0; k < x.planes.size(); ++k) {
      expect_same_vec(x.planes[k].normal, y.planes[k].normal);
      EXPECT_SAME(x.planes[k].zeta, y.planes[k].zeta);
    }
    EXPECT_EQ(x.effective_cuts, y.effective_cuts);
    EXPECT_SAME(x.uncut_volume, y.uncut_volume);
    EXPECT_SAME(x.curved_volume, y.curved_volume);
    EXPECT_SAME(x.ball_volume, y.ball_volume);
    const ShapeDescriptors &d = x.descriptors, &e = y.descriptors;
    EXPECT_SAME(d.volume, e.volume);
    EXPECT_SAME(d.surface_area, e.surface_area);
    EXPECT_SAME(d.equivalent_diameter, e.equivalent_diameter);
    EXPECT_SAME(d.sieve_size, e.sieve_size);
    EXPECT_SAME(d.box.long_dim, e.box.long_dim);
    EXPECT_SAME(d.box.intermediate_dim, e.box.intermediate_dim);
    EXPECT_SAME(d.box.short_dim, e.box.short_dim);
    EXPECT_SAME(d.sphericity, e.sphericity);
    EXPECT_EQ(d.zingg, e.zingg);
    EXPECT_EQ(d.needle, e.needle);
    EXPECT_EQ(d.flaky, e.flaky);
    ASSERT_EQ(x.clump.size(), y.clump.size());
    for (std::size_t k = 0; k < x.clump.size(); ++k) {
      expect_same_vec(x.clump[k].centre, y.clump[k].centre);
      EXPECT_SAME(x.clump[k].radius, y.clump[k].radius);
    }
    EXPECT_SAME(x.clump_coverage, y.clump_coverage);
  }
}

std::string text_of(const ParticleLibrary& lib) {
  std::ostringstream os;
  write_library(lib, os);
  return os.str();
}

std::string load_error(const std::string& text) {
  std::istringstream in(text);
  try {
    read_library(in, "corrupt.polylib");
  } catch (const LibraryError& e) {
    return e.what();
  }
  return "";
}

std::string dump_error(const json& j) { return load_error(j.dump()); }

#define EXPECT_HAS(text, part) EXPECT_NE((text).find(part), std::string::npos) << (text)

}  // namespace

class LibraryRoundTrip : public ::testing::TestWithParam<Representation> {};

TEST_P(LibraryRoundTrip, EveryNumberExactly) {
  ParticleLibrary lib = test::cached_library(GetParam()).library;
  ASSERT_GT(lib.particles.size(), 3u);
  // Awkward doubles where the format allows any finite value.
  lib.parameters.l_min = 0.1 + 0.2;
  lib.parameters.paper_factor = std::numeric_limits<double>::denorm_min();
  lib.parameters.size_divisor = 1.0 / 3.0;
  lib.parameters.fine_fraction = -0.0;
  lib.particles[0].descriptors.sphericity = 1e308;
  lib.particles[1].centroid.x() = std::nextafter(1.0, 2.0);
  const std::string text = text_of(lib);
  std::istringstream in(text);
  const ParticleLibrary back = read_library(in, "memory");
  expect_identical(lib, back);
  EXPECT_TRUE(std::signbit(back.parameters.fine_fraction));
  EXPECT_EQ(text_of(back), text);  // and writing again gives the same bytes
}

INSTANTIATE_TEST_SUITE_P(Representations, LibraryRoundTrip,
                         ::testing::Values(Representation::polyhedron, Representation::sphere, Representation::clump));

TEST(LibraryFile, WrittenAtomicallyAndReadBack) {
  const auto dir = test::scratch_dir("roundtrip");
  const std::string path = (dir / "lib.polylib").string();
  const ParticleLibrary& lib = test::cached_library(Representation::polyhedron).library;
  write_library_file(lib, path);
  expect_identical(lib, read_library_file(path));
  // Only the file itself: no temporary left next to it.
  int files = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    ++files;
    EXPECT_EQ(e.path().filename(), "lib.polylib");
  }
  EXPECT_EQ(files, 1);
  std::filesystem::remove_all(dir);
}

TEST(LibraryFile, RejectsCorruptFiles) {
  const std::string good = text_of(test::cached_library(Representation::polyhedron).library);
  const json doc = json::parse(good);
  std::string e;

  e = load_error(good.substr(0, good.size() / 2));
  EXPECT_HAS(e, "corrupt.polylib");
  EXPECT_HAS(e, "not valid JSON");

  e = load_error("");
  EXPECT_HAS(e, "not valid JSON");

  json j = doc;
  j["version"] = 3;
  e = dump_error(j);
  EXPECT_HAS(e, "version 3 is not supported (this build reads versions 1 to 2)");

  j = doc;
  j["format"] = "something-else";
  EXPECT_HAS(dump_error(j), "not a polydem particle library");

  j = doc;
  j["particles"][2]["vertices"][3][1] = std::nan("");  // written as null
  e = dump_error(j);
  EXPECT_HAS(e, "corrupt.polylib: particle 2: vertices[3][1]: expected a finite number");

  // A literal NaN token is not JSON at all.
  std::string text = good;
  const std::string key = "\"volume\":";
  text.replace(text.find(key) + key.size(), 1, "NaN,\"x\":0");
  EXPECT_HAS(load_error(text), "not valid JSON");

  j = doc;
  j["particles"][1]["volume"] = 1e300 * 1e10;  // infinity, written as null
  EXPECT_HAS(dump_error(j), "particle 1: volume: expected a finite number");

  // Inward faces: every face reversed.
  j = doc;
  for (auto& f : j["particles"][0]["faces"]) std::reverse(f.begin(), f.end());
  e = dump_error(j);
  EXPECT_HAS(e, "particle 0:");
  EXPECT_HAS(e, "oriented inward");

  // Non-convex: faces fanned into triangles (still planar), then one vertex
  // pushed towards the centroid, denting the surface.
  j = doc;
  {
    json& p = j["particles"][3];
    json tris = json::array();
    for (const auto& f : p["faces"])
      for (std::size_t k = 1; k + 1 < f.size(); ++k) tris.push_back({f[0], f[k], f[k + 1]});
    p["faces"] = tris;
    for (int a = 0; a < 3; ++a) p["vertices"][0][a] = 0.3 * p["vertices"][0][a].get<double>();
  }
  e = dump_error(j);
  EXPECT_HAS(e, "particle 3:");
  EXPECT_HAS(e, "not convex");

  // Not closed: a face removed.
  j = doc;
  j["particles"][4]["faces"].erase(0);
  e = dump_error(j);
  EXPECT_HAS(e, "particle 4:");
  EXPECT_HAS(e, "not closed");

  j = doc;
  j["particles"][0]["faces"][0][0] = 100000;
  EXPECT_HAS(dump_error(j), "particle 0: faces[0]: vertex index 100000 out of range");

  // Stored volume that the faces do not have.
  j = doc;
  j["particles"][1]["volume"] = 1.5 * j["particles"][1]["volume"].get<double>();
  EXPECT_HAS(dump_error(j), "particle 1: volume: stored volume");

  j = doc;
  j["particles"][1]["class"] = 7;
  EXPECT_HAS(dump_error(j), "particle 1: class: size class 7 out of range");

  j = doc;
  j["particles"][1].erase("centroid");
  EXPECT_HAS(dump_error(j), "particle 1: centroid: missing");

  EXPECT_HAS([] {
    try {
      read_library_file("/nonexistent/x.polylib");
    } catch (const LibraryError& e) {
      return std::string(e.what());
    }
    return std::string();
  }(), "cannot open");
}

// tests/io/data/library_v1.polylib was written before the parameters held typed
// enums, by: polygen generate --gradation samples/gradation/table1.toml --mass 0.2
// --min-size 20 --fines substitute --normals uniform --sphere fibonacci
// --sphere-resolution 12 --sphere-fit equal-volume --size-by sphere
// --correction none --within-class mass-log --seed 3 --no-vtk.
// The file format must not change: it reads back with the options it was made
// with, and writing it again gives the same bytes.
TEST(LibraryFile, EarlierFileReadsBackByteForByte) {
  const std::string path = POLYDEM_SOURCE_DIR "/tests/io/data/library_v1.polylib";
  std::ifstream in(path, std::ios::binary);
  ASSERT_TRUE(in) << path;
  const std::string before((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const ParticleLibrary lib = read_library_file(path);
  const LibraryParameters& p = lib.parameters;
  EXPECT_EQ(p.fines, FineTreatment::substitute);
  EXPECT_EQ(p.normals, NormalScheme::uniform);
  EXPECT_EQ(p.tessellation, SphereTessellation::fibonacci);
  EXPECT_EQ(p.resolution, 12);
  EXPECT_EQ(p.fit, SphereFit::equal_volume);
  EXPECT_EQ(p.size_by, SizeBy::sphere);
  EXPECT_EQ(p.correction, Correction::none);
  EXPECT_EQ(p.within_class, WithinClass::mass_log);
  EXPECT_EQ(p.seed, 3u);
  // Version 1 recorded a fixed sieve_directions = 200 and no tolerance.
  EXPECT_EQ(lib.version, 1);
  EXPECT_EQ(p.sieve_rel_tol, 0.0);
  ASSERT_FALSE(lib.particles.empty());
  EXPECT_EQ(text_of(lib), before);
}

// Version 2 records the sieve search's certified tolerance instead of the
// meaningless sieve_directions; the generator's libraries are version 2.
TEST(LibraryFile, Version2RecordsTheSieveTolerance) {
  const ParticleLibrary& lib = test::cached_library(Representation::polyhedron).library;
  EXPECT_EQ(lib.version, 2);
  EXPECT_EQ(lib.parameters.sieve_rel_tol, kSieveRelTol);
  const std::string text = text_of(lib);
  EXPECT_EQ(text.find("sieve_directions"), std::string::npos);
  const json doc = json::parse(text);
  EXPECT_EQ(doc["parameters"]["sieve_rel_tol"].get<double>(), 1e-4);
  // (That the stored sizes meet it is the gradation re-sieve's test.) The key
  // is checked: missing or out of range is refused.
  const auto error_with = [&](const std::function<void(json&)>& change) {
    json j = doc;
    change(j);
    try {
      std::istringstream in(j.dump());
      (void)read_library(in, "v.polylib");
    } catch (const LibraryError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_HAS(error_with([](json& j) { j["parameters"].erase("sieve_rel_tol"); }),
             "v.polylib: parameters: sieve_rel_tol");
  EXPECT_HAS(error_with([](json& j) { j["parameters"]["sieve_rel_tol"] = 0.0; }),
             "sieve_rel_tol: expected a relative tolerance in (0, 0.5)");
  EXPECT_HAS(error_with([](json& j) { j["parameters"]["sieve_rel_tol"] = 0.7; }), "expected a relative tolerance");
  // A version-1 document: sieve_directions is required and must be the 200
  // every version-1 writer stored.
  EXPECT_HAS(error_with([](json& j) {
               j["version"] = 1;
               j["parameters"].erase("sieve_rel_tol");
             }),
             "parameters: sieve_directions");
  EXPECT_HAS(error_with([](json& j) {
               j["version"] = 1;
               j["parameters"]["sieve_directions"] = 100;
             }),
             "sieve_directions: expected 200 in a version 1 library");
  EXPECT_EQ(error_with([](json& j) {
              j["version"] = 1;
              j["parameters"]["sieve_directions"] = 200;
            }),
            "");
}

// Every enum in the file is one of its table's names; anything else is refused
// with the key, the text and the names expected.
TEST(LibraryFile, RejectsUnknownNames) {
  const json doc = json::parse(text_of(test::cached_library(Representation::polyhedron).library));
  const struct {
    const char* key;
    const char* expected;
  } cases[] = {
      {"fines", "parameters: fines: fine treatment 'chop': expected scalp, substitute or scale"},
      {"normals", "parameters: normals: normal scheme 'chop': expected eq1, eq4 or uniform"},
      {"tessellation", "parameters: tessellation: sphere tessellation 'chop': expected icosphere or fibonacci"},
      {"fit", "parameters: fit: sphere fit 'chop': expected inscribed, circumscribed or equal-volume"},
      {"size_by", "parameters: size_by: size convention 'chop': expected sieve or sphere"},
      {"correction", "parameters: correction: correction 'chop': expected none, paper or exact"},
      {"within_class", "parameters: within_class: within-class distribution 'chop': expected uniform, log-uniform or mass-log"},
  };
  for (const auto& c : cases) {
    json j = doc;
    j["parameters"][c.key] = "chop";
    const std::string e = dump_error(j);
    EXPECT_EQ(e.rfind("corrupt.polylib: ", 0), 0u) << e;
    EXPECT_HAS(e, c.expected);
  }
  json j = doc;
  j["parameters"]["fines"] = 3;
  EXPECT_HAS(dump_error(j), "parameters: fines: expected a string");
  j = doc;
  j["particles"][2]["descriptors"]["zingg"] = "spheroid";
  EXPECT_HAS(dump_error(j), "particle 2: descriptors: zingg: Zingg class 'spheroid': expected equant, oblate, prolate or bladed");
  j = doc;
  j["representation"] = "cube";
  EXPECT_HAS(dump_error(j), "representation: representation 'cube': expected polyhedron, sphere or clump");
}

TEST(LibraryFile, RejectsClumpSphereOutside) {
  json j = json::parse(text_of(test::cached_library(Representation::clump).library));
  j["particles"][0]["clump"][0][0] = 1.0;  // 1 m away from a centimetre particle
  EXPECT_HAS(dump_error(j), "particle 0: clump[0]: sphere centre lies outside the polyhedron");
}

// ---- The CBOR encoding: the same schema, the same checks, bit-exact doubles.

namespace {

std::string cbor_of(const ParticleLibrary& lib) {
  std::ostringstream os;
  write_library(lib, os, LibraryEncoding::cbor);
  return os.str();
}

std::string cbor_error(const std::string& bytes) {
  std::istringstream in(bytes);
  try {
    read_library(in, "corrupt.polylib.cbor", LibraryEncoding::cbor);
  } catch (const LibraryError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(LibraryEncoding, ChosenByTheFileName) {
  EXPECT_EQ(library_encoding_for("a/table1.polylib.cbor"), LibraryEncoding::cbor);
  EXPECT_EQ(library_encoding_for("x.CBOR"), LibraryEncoding::cbor);
  EXPECT_EQ(library_encoding_for("table1.polylib"), LibraryEncoding::json);
  EXPECT_EQ(library_encoding_for("cbor"), LibraryEncoding::json);
  EXPECT_EQ(library_encoding_for("cbor.d/x.polylib"), LibraryEncoding::json);
}

class CborRoundTrip : public ::testing::TestWithParam<Representation> {};

TEST_P(CborRoundTrip, EveryNumberExactly) {
  ParticleLibrary lib = test::cached_library(GetParam()).library;
  ASSERT_GT(lib.particles.size(), 3u);
  lib.parameters.l_min = 0.1 + 0.2;
  lib.parameters.paper_factor = std::numeric_limits<double>::denorm_min();
  lib.parameters.size_divisor = 1.0 / 3.0;
  lib.parameters.fine_fraction = -0.0;
  lib.particles[0].descriptors.sphericity = 1e308;
  lib.particles[1].centroid.x() = std::nextafter(1.0, 2.0);
  lib.parameters.paper_p = 0.5;  // stored as a CBOR float32: must read back as the same double
  lib.parameters.porosity = 0.1f;  // as a float32
  const std::string bytes = cbor_of(lib);
  ASSERT_FALSE(bytes.empty());
  EXPECT_NE(bytes[0], '{');  // binary, not JSON text
  std::istringstream in(bytes);
  const ParticleLibrary back = read_library(in, "memory", LibraryEncoding::cbor);
  expect_identical(lib, back);
  EXPECT_TRUE(std::signbit(back.parameters.fine_fraction));
  EXPECT_EQ(cbor_of(back), bytes);
  // The same schema: the CBOR document, decoded, is the JSON document.
  EXPECT_EQ(json::from_cbor(bytes), json::parse(text_of(lib)));
  EXPECT_EQ(text_of(back), text_of(lib));
  EXPECT_LT(bytes.size(), text_of(lib).size());
}

INSTANTIATE_TEST_SUITE_P(Representations, CborRoundTrip,
                         ::testing::Values(Representation::polyhedron, Representation::sphere, Representation::clump));

TEST(CborFile, WrittenAndReadByExtension) {
  const auto dir = test::scratch_dir("cbor");
  const std::string path = (dir / "lib.polylib.cbor").string();
  const ParticleLibrary& lib = test::cached_library(Representation::clump).library;
  write_library_file(lib, path);
  std::ifstream f(path, std::ios::binary);
  std::stringstream raw;
  raw << f.rdbuf();
  EXPECT_EQ(raw.str(), cbor_of(lib));
  expect_identical(lib, read_library_file(path));
  // A JSON file given a .cbor name is refused, naming the file.
  const std::string misnamed = (dir / "json.cbor").string();
  {
    std::ofstream out(misnamed, std::ios::binary);
    write_library(lib, out);
  }
  try {
    read_library_file(misnamed);
    ADD_FAILURE() << "a JSON file read as CBOR";
  } catch (const LibraryError& e) {
    EXPECT_HAS(std::string(e.what()), misnamed + ": not valid CBOR");
  }
  std::filesystem::remove_all(dir);
}

TEST(CborFile, RejectsCorruptAndTruncatedFiles) {
  const ParticleLibrary& lib = test::cached_library(Representation::polyhedron).library;
  const std::string good = cbor_of(lib);
  std::string e;
  for (const std::size_t keep : {std::size_t{0}, std::size_t{1}, good.size() / 3, good.size() / 2, good.size() - 1}) {
    SCOPED_TRACE(keep);
    e = cbor_error(good.substr(0, keep));
    EXPECT_HAS(e, "corrupt.polylib.cbor: not valid CBOR (truncated or corrupt file)");
  }
  EXPECT_HAS(cbor_error(good + "x"), "not valid CBOR");  // trailing bytes
  // Found by fuzz_library_cbor: deeply nested arrays overflowed the stack of
  // the (recursive) decoder. 200,000 one-element arrays around a null.
  EXPECT_HAS(cbor_error(std::string(200000, '\x81') + '\xf6'), "nested deeper than 32 levels");
  std::string maps;  // {"k": {"k": ...}}
  for (int i = 0; i < 100000; ++i) maps += "\xa1\x61k";
  EXPECT_HAS(cbor_error(maps + '\xf6'), "nested deeper than 32 levels");

  // The same validation as JSON: a NaN (CBOR can store one) and a bad version.
  json doc = json::from_cbor(good);
  doc["particles"][2]["vertices"][3][1] = std::nan("");
  const std::vector<std::uint8_t> with_nan = json::to_cbor(doc);
  EXPECT_HAS(cbor_error(std::string(with_nan.begin(), with_nan.end())),
             "corrupt.polylib.cbor: particle 2: vertices[3][1]: expected a finite number");
  doc = json::from_cbor(good);
  doc["version"] = 3;
  const std::vector<std::uint8_t> v2 = json::to_cbor(doc);
  EXPECT_HAS(cbor_error(std::string(v2.begin(), v2.end())), "version 3 is not supported");

  // Flipped bytes: either read (a changed number may still be valid) or
  // refused as a LibraryError naming the file; nothing else escapes.
  std::uint64_t state = 12345;
  int refused = 0;
  for (int trial = 0; trial < 200; ++trial) {
    std::string bad = good;
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    bad[(state >> 17) % bad.size()] ^= static_cast<char>(1 + (state >> 40) % 255);
    std::istringstream in(bad);
    try {
      read_library(in, "flip.cbor", LibraryEncoding::cbor);
    } catch (const LibraryError& err) {
      ++refused;
      EXPECT_EQ(std::string(err.what()).rfind("flip.cbor: ", 0), 0u) << err.what();
    }
  }
  EXPECT_GT(refused, 0);
}
