#pragma once
// The tiny direct shear sample the scene tests share: 20-30 mm pebbles for an
// 8 x 8 x 6 cm box at void ratio 0.6, and a scene small enough for the
// sanitizer pass.
#include <filesystem>
#include <string>
#include <unistd.h>
#include <vector>

#include "polydem/geometry/convex_shape.hpp"
#include "polydem/gradation/generator.hpp"
#include "polydem/scenes/shear_test_spec.hpp"

namespace polydem::test {

/// A cube of edge a [m] centred at the origin.
inline ConvexShape cube(double a) {
  std::vector<Vec3> v;
  for (int i = 0; i < 8; ++i) v.emplace_back(i & 1 ? a / 2 : -a / 2, i & 2 ? a / 2 : -a / 2, i & 4 ? a / 2 : -a / 2);
  return ConvexShape::from_points(v);
}

inline ParticleLibrary tiny_library(Representation rep) {
  GenerateSettings s;
  s.curve.name = "tiny";
  s.curve.points = {{0.030, 100, 0}, {0.025, 50, 0}, {0.020, 0, 0}};
  s.gradation = model_gradation(s.curve, 0.020, FineTreatment::scalp);
  s.amount = amount_from_box(Vec3(0.08, 0.08, 0.06), 0.6 / 1.6, 2650);
  s.particle.sphere = {SphereTessellation::icosphere, 1, SphereFit::inscribed};
  s.representation = rep;
  s.clump_spheres = 4;
  s.build_all_modes = false;
  s.seed = 1;
  return generate_library(s).library;
}

/// One or two stresses, a short shear.
inline ShearTestSpec tiny_spec(const std::string& library, std::vector<double> stresses) {
  ShearTestSpec s;
  s.source = "tiny test scene";
  s.library_path = library;
  s.box = {0.08, 0.08, 0.03, 0.03, 0.0};
  s.normal_stress_kpa = std::move(stresses);
  s.max_shear_displacement = 0.003;
  s.placement_height_factor = 2.5;
  s.growth_steps = 2000;
  s.max_settle_steps = 60000;
  s.settle_unbalanced_ratio = 0.02;
  s.max_loading_steps = 100000;
  s.servo_hold_steps = 500;
  s.output_every = 100;
  s.threads = 2;
  // 0.6 of the one-contact bound, which for the manifold law includes its
  // depth stiffness 4.16 kn (so about 0.3 of the bound at kn, 0.2 of the
  // former estimate, for polyhedra): these scenes' stage lengths are short
  // step counts, and the polyhedron study's box and plane shear stresses (a
  // mean of about 1.5 kPa) agreed within their 0.57 kPa at 0.3 of the bound at
  // kn but not at 0.15 or 0.2 (at the former 0.1 the sample did not settle)
  s.dt_safety = 0.6;
  return s;
}

/// A per-process path in the temporary directory.
inline std::string temp_path(const std::string& tag) {
  return (std::filesystem::temp_directory_path() / ("polydem_scenes_" + std::to_string(::getpid()) + "_" + tag))
      .string();
}

}  // namespace polydem::test
