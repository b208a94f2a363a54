// polyshear: the direct shear test on a particle library.
//   polyshear SCENE.toml -o OUTDIR [--library LIB] [--stress KPA]... [--force] [--quiet]
//   polyshear merge RUNDIR... -o OUTDIR [--force]
//   polyshear compare SCENE.toml --polyhedron LIB --sphere LIB [--clump LIB] -o OUTDIR
//   polyshear study STUDY.toml -o OUTDIR [--jobs N] [--knob NAME]...
// The pipeline lives in scenes/shear_run.hpp and the study in
// scenes/trade_study.hpp; this tool parses the command line, runs the study's
// programs (polyshear_study.cpp) and prints what the run did.
#include <csignal>
#include <cstdio>
#include <filesystem>

#include "cli_common.hpp"
#include "polydem/scenes/shear_run.hpp"
#include "polydem/scenes/shear_test_spec.hpp"
#include "polydem/scenes/trade_study.hpp"
#include "polyshear_study.hpp"

using namespace polydem;

namespace {

void print_result(const ShearRunResult& r) {
  std::printf("  %-8s %10s %10s %10s %10s %10s %9s %9s %9s %8s\n", "sigma", "tau_peak", "d_peak", "tau_res",
              "tau_start", "sigma_fb", "dilation", "contract", "e_load", "I");
  std::printf("  %-8s %10s %10s %10s %10s %10s %9s %9s %9s %8s\n", "[kPa]", "[kPa]", "[mm]", "[kPa]", "[kPa]", "[kPa]",
              "[mm]", "[mm]", "", "");
  for (const StressResult& t : r.tests)
    std::printf("  %-8.0f %10.2f %10.2f %10.2f %10.2f %10.2f %9.2f %9.2f %9.3f %8.1e%s\n", t.normal_stress_kpa,
                t.nominal.peak_shear_stress_kpa, 1e3 * t.nominal.peak_shear_displacement_m,
                t.nominal.residual_shear_stress_kpa, t.loading.shear_stress_kpa, t.plane_normal_stress_at_peak_kpa,
                1e3 * t.max_dilation_m, 1e3 * t.max_contraction_m, t.void_ratio_after_loading, t.inertial_number,
                t.failure.empty() ? "" : "  (failed)");
  std::printf("  (stresses on the nominal area L W; peak: the largest window mean; dilation / contract: the plate's\n"
              "  highest rise above / deepest sinking below its start; e_load: void ratio to the plate)\n");
  if (r.has_fit) {
    std::printf("  Mohr-Coulomb, nominal area L W (main):     phi = %.1f deg, c = %.1f kPa, r2 = %.3f\n",
                r.mohr_coulomb.friction_angle_deg, r.mohr_coulomb.cohesion_kpa, r.mohr_coulomb.r2);
    std::printf("  Mohr-Coulomb, corrected area W (L - d):    phi = %.1f deg, c = %.1f kPa, r2 = %.3f\n",
                r.mohr_coulomb_corrected.friction_angle_deg, r.mohr_coulomb_corrected.cohesion_kpa,
                r.mohr_coulomb_corrected.r2);
    std::printf("  Mohr-Coulomb, force-balance normal stress: phi = %.1f deg, c = %.1f kPa, r2 = %.3f\n",
                r.mohr_coulomb_force_balance.friction_angle_deg, r.mohr_coulomb_force_balance.cohesion_kpa,
                r.mohr_coulomb_force_balance.r2);
  }
  for (const std::string& w : r.warnings) std::printf("  warning: %s\n", w.c_str());
  if (r.cpu_s > 0)
    std::printf("  time: %.0f s wall, %.0f s CPU, peak memory %.0f MB\n", r.wall_s, r.cpu_s, r.peak_rss_mb);
  std::printf("  summary: %s\n", r.summary_path.c_str());
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"polyshear: direct shear test of a polydem particle library (scene file: docs/scene-format.md)"};
  std::string scene_path;
  ShearRunOptions opt;
  bool quiet = false;
  app.add_option("scene", scene_path, "scene file (TOML): library, box [m], material, test, packing");
  app.add_option("-o,--output", opt.out_dir, "run directory (created if missing)")->capture_default_str();
  std::string library_override;
  app.add_option("--library", library_override, "particle library to use instead of the scene's library.path");
  app.add_option("--stress", opt.stresses, "run only this normal stress [kPa] (repeatable; one of the scene's)");
  std::vector<std::string> overrides;
  app.add_option("--set", overrides, "override a scene key, SECTION.KEY=VALUE in TOML syntax (repeatable), e.g. "
                                     "--set time.safety=0.2 --set contact.law='\"volume\"'");
  app.add_flag("--force", opt.force, "replace the results (or checkpoints) of an earlier run in the directory");
  std::string resume_dir;
  app.add_option("--resume", resume_dir, "continue the interrupted run in this directory (scene, library and "
                                         "stresses as saved there)");
  app.add_flag("-q,--quiet", quiet, "print nothing but errors");
  app.set_version_flag("--version", "polyshear 0.2.0");

  CLI::App* merge = app.add_subcommand("merge", "merge single-stress run directories into one summary and fit");
  std::vector<std::string> merge_dirs;
  std::string merge_out;
  bool merge_force = false;
  merge->add_option("runs", merge_dirs, "run directories (polyshear --stress)")->required();
  merge->add_option("-o,--output", merge_out, "output directory")->required();
  merge->add_flag("--force", merge_force, "replace an earlier merged summary");
  merge->fallthrough();  // -q after the subcommand

  CLI::App* compare = app.add_subcommand(
      "compare", "the same scene as spheres, clumps and polyhedra: peak strength and friction angle side by side");
  std::string cmp_scene, cmp_out = "out/polyshear-compare", lib_poly, lib_sphere, lib_clump;
  bool cmp_force = false;
  compare->add_option("scene", cmp_scene, "scene file (its library.path is replaced by the ones given)")->required();
  compare->add_option("--polyhedron", lib_poly, "library of cut-sphere polyhedra");
  compare->add_option("--sphere", lib_sphere, "library of spheres (same gradation and seed)");
  compare->add_option("--clump", lib_clump, "library of clumps (same gradation and seed)");
  compare->add_option("-o,--output", cmp_out, "output directory")->capture_default_str();
  compare->add_flag("--force", cmp_force, "replace an earlier comparison");
  compare->fallthrough();

  CLI::App* study = app.add_subcommand(
      "study", "the speed/accuracy trade study: a reduced scene over each knob, several seeds (docs/tradeoff.md)");
  std::string study_file;
  TradeStudyOptions study_opt;
  study->add_option("study", study_file, "study file (TOML), e.g. samples/study/tradeoff.toml")->required();
  study->add_option("-o,--output", study_opt.out_dir, "study directory (finished runs in it are reused)")
      ->capture_default_str();
  study->add_option("--jobs", study_opt.jobs, "runs side by side")->capture_default_str();
  study->add_option("--knob", study_opt.only, "run only this knob (repeatable)");
  study->fallthrough();

  return cli::run_tool("polyshear", app, argc, argv, [&] {
    if (study->parsed()) {
      const TradeStudySpec spec = read_trade_study(study_file);
      cli::ProcessLauncher launcher(std::filesystem::canonical("/proc/self/exe").parent_path().string());
      study_opt.progress = !quiet;
      const TradeStudyResult r = run_trade_study(spec, study_opt, launcher);
      std::size_t failed = 0;
      for (const StudyRun& run : r.runs) failed += !run.ok;
      if (!quiet)
        std::printf("polyshear study: %zu runs (%zu failed) in %.0f s\n  table: %s\n  figures: %s\n", r.runs.size(),
                    failed, r.wall_s, r.table_path.c_str(), r.csv_path.c_str());
      return failed ? cli::kExitFailure : 0;
    }
    if (compare->parsed()) {
      const ShearTestSpec spec = read_shear_test_spec(cmp_scene);
      std::vector<std::pair<Representation, std::string>> libs;
      if (!lib_sphere.empty()) libs.emplace_back(Representation::sphere, lib_sphere);
      if (!lib_clump.empty()) libs.emplace_back(Representation::clump, lib_clump);
      if (!lib_poly.empty()) libs.emplace_back(Representation::polyhedron, lib_poly);
      if (libs.size() < 2) throw cli::InputError("compare: give at least two of --polyhedron, --sphere, --clump");
      ShearRunOptions o;
      o.out_dir = cmp_out, o.force = cmp_force, o.progress = !quiet;
      std::signal(SIGINT, [](int) { request_shear_stop(); });
      const ShearComparison c = compare_representations(spec, libs, o);
      if (!quiet) {
        std::printf("polyshear compare: %s\n  %-12s %9s %12s %10s %6s\n", cmp_scene.c_str(), "particles", "count",
                    "phi [deg]", "c [kPa]", "r2");
        for (const auto& [rep, r] : c.runs)
          std::printf("  %-12s %9zu %12.1f %10.1f %6.3f\n", to_string(rep).c_str(), r.sample_info.particles,
                      r.has_fit ? r.mohr_coulomb.friction_angle_deg : NAN, r.has_fit ? r.mohr_coulomb.cohesion_kpa : NAN,
                      r.has_fit ? r.mohr_coulomb.r2 : NAN);
        std::printf("  table: %s, plot: %s\n", c.table_path.c_str(), c.plot_path.c_str());
      }
      return 0;
    }
    if (merge->parsed()) {
      const ShearRunResult r = merge_shear_runs(merge_dirs, merge_out, merge_force);
      if (!quiet) {
        std::printf("polyshear merge: %zu tests from %zu runs\n", r.tests.size(), merge_dirs.size());
        print_result(r);
      }
      return 0;
    }
    if (!resume_dir.empty()) {
      scene_path = resume_scene(resume_dir, &library_override, &opt.stresses, &overrides);
      opt.out_dir = resume_dir;
      opt.resume = true;
    }
    if (scene_path.empty()) throw cli::InputError("a scene file is required (polyshear SCENE.toml -o DIR)");
    ShearTestSpec spec = read_shear_test_spec(scene_path, overrides);
    if (!library_override.empty()) spec.library_path = library_override;
    // Ctrl-C: checkpoint every running stress, then stop.
    std::signal(SIGINT, [](int) { request_shear_stop(); });
    std::signal(SIGTERM, [](int) { request_shear_stop(); });
    opt.progress = !quiet;
    ShearRunResult r;
    try {
      r = run_shear_test(spec, opt);
    } catch (const ShearInterrupted& e) {
      std::fprintf(stderr, "polyshear: %s: polyshear --resume %s\n", e.what(), opt.out_dir.c_str());
      return 130;
    }
    if (!quiet) {
      const PreparedSample& s = r.sample_info;
      std::printf("polyshear: %zu %s particles from %s, law %s\n", s.particles,
                  to_string(s.representation).c_str(), spec.library_path.c_str(), to_string(spec.law).c_str());
      std::printf("  prepared: height %.4f m, void ratio %.3f (%.3f filling the nominal box), grown at friction %.2g, "
                  "dt %.3g s (%s), %.1f s\n",
                  s.height, s.void_ratio, void_ratio_of_box(spec.box, s.solid_volume), s.growth_friction, s.dt,
                  s.dt_limit.c_str(), s.growth_wall_s);
      print_result(r);
    }
    if (r.failed() > 0) {
      std::fprintf(stderr, "polyshear: %zu of %zu normal stresses failed (see the warnings in %s)\n", r.failed(),
                   r.tests.size(), r.summary_path.c_str());
      return cli::kExitFailure;
    }
    return 0;
  });
}
