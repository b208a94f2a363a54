#pragma once
// Small generated libraries shared by the io tests (built once per process).
#include <filesystem>
#include <string>
#include <unistd.h>

#include "polydem/gradation/generator.hpp"

namespace polydem::test {

inline GeneratedLibrary small_library(Representation rep) {
  GradationCurve c;
  c.name = "io test curve";
  c.source = "inline";
  c.points = {{0.020, 100, 0}, {0.015, 50, 0}, {0.010, 0, 0}};
  GenerateSettings s;
  s.curve = c;
  s.gradation = model_gradation(c, 0.010, FineTreatment::scalp);
  s.amount = amount_from_box(Vec3(0.03, 0.03, 0.03), 0.25, 2650);
  s.particle.sphere = {SphereTessellation::icosphere, 1, SphereFit::inscribed};
  s.representation = rep;
  s.clump_spheres = 3;
  s.seed = 5;
  s.generator = "test";
  return generate_library(s);
}

inline const GeneratedLibrary& cached_library(Representation rep) {
  static const GeneratedLibrary libs[3] = {small_library(Representation::polyhedron), small_library(Representation::sphere),
                                           small_library(Representation::clump)};
  return libs[static_cast<int>(rep)];
}

/// A fresh empty directory for one test.
inline std::filesystem::path scratch_dir(const std::string& tag) {
  const auto dir = std::filesystem::temp_directory_path() / ("polydem_io_" + std::to_string(::getpid()) + "_" + tag);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

}  // namespace polydem::test
