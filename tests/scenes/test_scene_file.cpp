// Scene files: defaults, values read, and clear errors for bad input.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <utility>

#include "polydem/scenes/shear_test_spec.hpp"

using namespace polydem;

namespace {

std::string write_scene(const std::string& name, const std::string& text) {
  const std::string path = std::string(POLYDEM_BINARY_DIR) + "/" + name;
  std::ofstream(path) << text;
  return path;
}

std::string error_of(const std::string& text) {
  const std::string path = write_scene("bad_scene.toml", text);
  try {
    read_shear_test_spec(path);
  } catch (const std::invalid_argument& e) {
    std::remove(path.c_str());
    return e.what();
  }
  std::remove(path.c_str());
  return "";
}

}  // namespace

TEST(SceneFile, ReadsTheBundledSample) {
  const ShearTestSpec s = read_shear_test_spec(std::string(POLYDEM_SOURCE_DIR) + "/samples/shear/table1.toml");
  EXPECT_DOUBLE_EQ(s.box.length, 0.3);
  EXPECT_DOUBLE_EQ(s.box.height(), 0.2);
  EXPECT_DOUBLE_EQ(s.material.kn, 1e6);
  EXPECT_DOUBLE_EQ(s.material.kn_ks, 2.5);
  EXPECT_DOUBLE_EQ(s.material.friction, 0.4);
  EXPECT_EQ(s.normal_stress_kpa, (std::vector<double>{50, 100, 150, 200}));
  EXPECT_DOUBLE_EQ(s.shear_rate, 0);  // unset: chosen for a quasi-static inertial number
  EXPECT_EQ(s.law, ContactLaw::manifold);
  EXPECT_NE(s.library_path.find("out/quickstart/table1.polylib"), std::string::npos);
}

TEST(SceneFile, ErrorsNameTheKeyAndTheExpectation) {
  const std::string lib = "[library]\npath = \"x.polylib\"\n";
  EXPECT_NE(error_of("[box]\nlength = 0.3\n").find("library: missing table"), std::string::npos);
  EXPECT_NE(error_of(lib + "[box]\nlength = -1\n").find("box.length: value -1 out of range"), std::string::npos);
  EXPECT_NE(error_of(lib + "[box]\nlenght = 1\n").find("box.lenght: unknown key"), std::string::npos);
  EXPECT_NE(error_of(lib + "[material]\nkn = \"stiff\"\n").find("material.kn: expected a number"), std::string::npos);
  EXPECT_NE(error_of(lib + "[test]\nnormal_stress_kpa = [50, -1]\n").find("test.normal_stress_kpa"), std::string::npos);
  EXPECT_NE(error_of(lib + "[packing]\ninitial_scale = 1.5\n").find("packing.initial_scale"), std::string::npos);
  EXPECT_NE(error_of(lib + "[packing]\nattempts = 2.7\n").find("packing.attempts: expected an integer"), std::string::npos);
  EXPECT_NE(error_of("[library\n").find("bad_scene.toml:1"), std::string::npos);
  EXPECT_THROW(read_shear_test_spec("/nonexistent/scene.toml"), std::invalid_argument);
}

TEST(SceneFile, EveryBundledSceneReads) {
  int n = 0;
  for (const auto& e : std::filesystem::directory_iterator(std::string(POLYDEM_SOURCE_DIR) + "/samples/shear")) {
    if (e.path().extension() != ".toml") continue;
    EXPECT_NO_THROW(read_shear_test_spec(e.path().string())) << e.path();
    ++n;
  }
  EXPECT_GE(n, 5);  // quick, tiny, table1 as polyhedra, spheres, clumps
}

TEST(SceneFile, UnknownKeysSuggestTheNearestValidOne) {
  const std::string lib = "[library]\npath = \"x.polylib\"\n";
  EXPECT_NE(error_of(lib + "[box]\nlenght = 1\n").find("did you mean 'box.length'?"), std::string::npos);
  EXPECT_NE(error_of(lib + "[contact]\nlaw = \"volum\"\n").find("expected point, manifold or volume"),
            std::string::npos);
  EXPECT_NE(error_of(lib + "[growht]\nsteps = 1\n").find("did you mean 'growth'?"), std::string::npos);
  EXPECT_NE(error_of(lib + "[time]\nsafety = 0\n").find("time.safety: value 0 out of range"), std::string::npos);
  EXPECT_NE(error_of(lib + "[test]\nmax_shear_displacement = nan\n").find("test.max_shear_displacement"),
            std::string::npos);
  EXPECT_NE(error_of(lib + "[output]\nsample_csv = 1\n").find("output.sample_csv: expected true or false"),
            std::string::npos);
}

TEST(SceneFile, OverridesReplaceKeysWithTheFilesChecks) {
  const std::string path = write_scene("override_scene.toml", "[library]\npath = \"x.polylib\"\n[time]\nsafety = 0.1\n");
  const ShearTestSpec s = read_shear_test_spec(
      path, {"time.safety=0.25", "contact.law=\"volume\"", "test.normal_stress_kpa=[70]", "output.vtk=false"});
  EXPECT_DOUBLE_EQ(s.dt_safety, 0.25);           // replaced
  EXPECT_EQ(s.law, ContactLaw::volume);          // a table the file does not have
  EXPECT_EQ(s.normal_stress_kpa, (std::vector<double>{70}));
  EXPECT_FALSE(s.write_vtk);
  EXPECT_EQ(s.overrides.size(), 4u);             // recorded for the outputs
  EXPECT_TRUE(read_shear_test_spec(path).write_vtk);
  const auto error = [&](const std::string& o) {
    try {
      read_shear_test_spec(path, {o});
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(error("time.safety").find("--set time.safety: expected SECTION.KEY=VALUE"), std::string::npos);
  EXPECT_NE(error("safety=0.2").find("expected SECTION.KEY=VALUE"), std::string::npos);
  EXPECT_NE(error("time.safety=abc").find("--set time.safety=abc: the value is not TOML"), std::string::npos);
  EXPECT_NE(error("time.safety=-1").find("time.safety: value -1 out of range"), std::string::npos);
  EXPECT_NE(error("time.safty=0.2").find("did you mean 'time.safety'?"), std::string::npos);
  EXPECT_NE(error("library.path.x=1").find("library.path.x"), std::string::npos);
  EXPECT_NE(error("output.vtk=1").find("output.vtk: expected true or false"), std::string::npos);
  try {
    read_shear_test_spec(path, {"output.vtk=false", "output.vtk_every=10"});
    ADD_FAILURE() << "frames without VTK accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("output.vtk_every: VTK frames asked for with output.vtk = false"),
              std::string::npos) << e.what();
  }
  std::remove(path.c_str());
}

TEST(SceneFile, MeasurementKeysAreReadAndCheckedNamingFileKeyValueAndRange) {
  const std::string lib = "[library]\npath = \"x.polylib\"\n";
  const std::string path = write_scene("measurement_scene.toml", lib +
                                           "[test]\nmax_shear_displacement = 0.006\npeak_window = 0.001\n"
                                           "residual_fraction = 0.2\n[loading]\nvelocity_fraction = 0.01\n"
                                           "horizontal_fraction = 0.05\n[growth]\nfriction = 0.1\n");
  const ShearTestSpec s = read_shear_test_spec(path);
  EXPECT_EQ(s.growth_friction, 0.1);
  EXPECT_DOUBLE_EQ(s.peak_window, 0.001);
  EXPECT_DOUBLE_EQ(s.residual_fraction, 0.2);
  EXPECT_DOUBLE_EQ(s.loading_velocity_fraction, 0.01);
  EXPECT_DOUBLE_EQ(s.loading_horizontal_fraction, 0.05);
  std::remove(path.c_str());
  const ShearTestSpec d = read_shear_test_spec(write_scene("default_scene.toml", lib));
  EXPECT_DOUBLE_EQ(d.peak_window, 5e-4);
  EXPECT_DOUBLE_EQ(d.residual_fraction, 0.1);
  EXPECT_FALSE(d.growth_friction.has_value());  // the material's
  const auto has = [](const std::string& what, const std::string& part) {
    return what.find(part) != std::string::npos;
  };
  // each bad value, and the part of the error it must give
  const std::pair<const char*, const char*> bad[] = {
      {"[test]\npeak_window = -0.001\n", "bad_scene.toml: test.peak_window: value -0.001 out of range: expected (0, inf]"},
      {"[test]\nmax_shear_displacement = 0.004\npeak_window = 0.005\n",
       "test.peak_window: value 0.005 exceeds test.max_shear_displacement = 0.004"},
      {"[test]\nresidual_fraction = 0\n", "test.residual_fraction: value 0 out of range: expected (0, 1]"},
      {"[test]\nresidual_fraction = 1.5\n", "test.residual_fraction: value 1.5 out of range"},
      {"[loading]\nvelocity_fraction = 0\n", "loading.velocity_fraction: value 0 out of range: expected (0, inf]"},
      {"[loading]\nhorizontal_fraction = \"small\"\n", "loading.horizontal_fraction: expected a number"},
      {"[test]\npeak_windw = 0.001\n", "did you mean 'test.peak_window'?"},
      {"[growth]\nfriction = -0.1\n", "growth.friction: value -0.1 out of range: expected [0, inf]"},
  };
  for (const auto& [toml, part] : bad) {
    const std::string e = error_of(lib + toml);
    EXPECT_TRUE(has(e, part)) << e;
  }
}
