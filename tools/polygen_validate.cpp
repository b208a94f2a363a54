// polygen validate: the exact volume removed by the paper's cutting scheme
// against the paper's estimate (Eq. 5-13) and its 0.8 correction factor.
#include <cstdio>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "cli_common.hpp"
#include "polydem/gradation/volume_validation.hpp"
#include "polygen_commands.hpp"

namespace polydem::polygen {
namespace {

struct Options {
  int particles = 1000;
  int planes = 3;
  std::vector<double> zeta{0.3, 0.4, 0.5};
  double l_min = -1;  // < 0: use the zeta set
  std::string normals = "eq4";
  std::string sphere = "icosphere";
  int resolution = 2;
  std::string fit = "inscribed";
  int grid_bits = 30;
  std::uint64_t seed = 1;
  double radius = 0.01;
  bool json = false;
  bool sweep = false;
};

ValidationSpec make_spec(const Options& o, int planes, const std::vector<double>& zeta, double l_min) {
  ValidationSpec v;
  v.particles = o.particles;
  v.radius = o.radius;
  v.seed = o.seed;
  ParticleSpec& p = v.particle;
  p.sphere = {parse_tessellation(o.sphere), o.resolution, parse_fit(o.fit)};
  p.grid_bits = o.grid_bits;
  p.cuts.plane_count = planes;
  p.cuts.normals = parse_normal_scheme(o.normals);
  if (l_min >= 0) {
    p.cuts.zeta_set.clear();
    p.cuts.l_min = l_min;
  } else {
    p.cuts.zeta_set = zeta;
  }
  if (planes <= 0) throw cli::InputError("--planes: the cutting scheme needs at least 1 plane, got " + std::to_string(planes));
  validate(p.cuts);
  return v;
}

std::string zeta_label(const CutSpec& c) {
  std::ostringstream os;
  if (c.zeta_set.empty()) {
    os << "U[" << c.l_min << ",1]";
  } else {
    os << "{";
    for (std::size_t i = 0; i < c.zeta_set.size(); ++i) os << (i ? "," : "") << c.zeta_set[i];
    os << "}";
  }
  return os.str();
}

nlohmann::json to_json(const ValidationResult& r) {
  const CutSpec& c = r.spec.particle.cuts;
  nlohmann::json j;
  j["planes"] = c.plane_count;
  j["zeta"] = c.zeta_set.empty() ? nlohmann::json{{"l_min", c.l_min}} : nlohmann::json(c.zeta_set);
  j["normals"] = to_string(c.normals);
  j["particles"] = r.spec.particles;
  j["p_cut"] = r.paper.p_cut;
  j["p_all"] = r.paper.p_all;
  j["p_corrected"] = r.paper.p_corrected;
  j["paper_coefficient"] = r.paper.coefficient;
  j["paper_p3"] = r.paper.p3;
  j["removed_mean"] = r.removed.mean;
  j["removed_sd"] = r.removed.sd;
  j["removed_min"] = r.removed.min;
  j["removed_max"] = r.removed.max;
  j["curved_removed_mean"] = r.curved_removed.mean;
  j["curved_removed_sd"] = r.curved_removed.sd;
  j["implied_coefficient"] = r.implied_coefficient;
  j["curved_implied_coefficient"] = r.curved_implied_coefficient;
  j["independent_caps"] = r.independent_caps;
  j["mean_effective_cuts"] = r.mean_effective_cuts;
  j["uncut_to_ball_volume"] = r.uncut_to_ball;
  j["seconds"] = r.seconds;
  return j;
}

void print_table(const std::vector<ValidationResult>& runs, const Options& o) {
  const ParticleSpec& p = runs.front().spec.particle;
  std::printf("Volume removed by the paper's cutting scheme: %d particles per row, %s normals, %s sphere (%d vertices, %s), seed %llu\n",
              o.particles, o.normals.c_str(), o.sphere.c_str(), sphere_vertex_count(p.sphere), o.fit.c_str(),
              static_cast<unsigned long long>(o.seed));
  std::printf("  paper: Eq. 5-13 (p_corrected = %.2f p_all); exact: 1 - V/V_uncut (polyhedra), 1 - V/V_ball (curved bodies)\n\n",
              runs.front().paper.coefficient);
  std::printf("%6s %-14s %8s %8s %11s | %12s %10s %12s %9s | %9s %9s | %8s\n", "planes", "zeta", "p_cut", "p_all",
              "p_corrected", "removed_mean", "removed_sd", "curved_mean", "curved_sd", "implied", "implied_c", "no_overlap");
  for (const ValidationResult& r : runs)
    std::printf("%6d %-14s %8.4f %8.4f %11.4f | %12.4f %10.4f %12.4f %9.4f | %9.4f %9.4f | %8.4f\n",
                r.spec.particle.cuts.plane_count, zeta_label(r.spec.particle.cuts).c_str(), r.paper.p_cut, r.paper.p_all,
                r.paper.p_corrected, r.removed.mean, r.removed.sd, r.curved_removed.mean, r.curved_removed.sd,
                r.implied_coefficient, r.curved_implied_coefficient, r.independent_caps);
  std::printf("\nimplied = removed_mean / p_all (polyhedra), implied_c = curved_mean / p_all: the factor in place of 0.8.\n"
              "no_overlap = planes x mean cap volume fraction zeta^2 (3 - zeta) / 4: removal if caps never overlapped.\n");
}

}  // namespace

Command add_validate(CLI::App& app) {
  auto opts = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand(
      "validate",
      "exact volume removed by the paper's cuts vs its estimate (Eq. 5-13) and 0.8 factor; prints a table (or JSON)");
  Options& o = *opts;
  cmd->add_option("-n,--particles", o.particles, "number of cut particles per configuration")->capture_default_str()->check(CLI::PositiveNumber);
  cmd->add_option("--planes", o.planes, "cutting planes per particle")->capture_default_str();
  auto* zeta = cmd->add_option("--zeta", o.zeta, "discrete set of cutting ratios zeta in (0, 1], drawn uniformly")
                   ->delimiter(',')->capture_default_str();
  cmd->add_option("--l-min", o.l_min, "draw zeta from Eq. 3, uniform in (l_min, 1], instead of a set")->excludes(zeta)->check(CLI::Range(0.0, 1.0));
  cmd->add_option("--normals", o.normals, "plane normals: eq1, eq4 (paper, Eq. 4) or uniform")->capture_default_str();
  cmd->add_option("--sphere", o.sphere, "sphere tessellation: icosphere or fibonacci")->capture_default_str();
  cmd->add_option("--resolution", o.resolution, "icosphere level (2: 162 vertices) or fibonacci vertex count")->capture_default_str();
  cmd->add_option("--fit", o.fit, "polyhedron vs sphere: inscribed, circumscribed or equal-volume")->capture_default_str();
  cmd->add_option("--grid-bits", o.grid_bits, "exact inputs snapped to multiples of 2^-bits of the radius")->capture_default_str();
  cmd->add_option("--seed", o.seed, "random seed (mt19937_64; particle i uses a stream derived from it)")->capture_default_str();
  cmd->add_option("--radius", o.radius, "sphere radius [m] (results are scale-free)")->capture_default_str();
  cmd->add_flag("--json", o.json, "print JSON instead of a table");
  cmd->add_flag("--sweep", o.sweep, "also run other zeta sets and plane counts (1-6 planes)");
  return [opts] {
    const Options& o = *opts;
    std::vector<ValidationResult> runs;
    runs.push_back(run_volume_validation(make_spec(o, o.planes, o.zeta, o.l_min)));
    if (o.sweep) {
      const std::vector<std::vector<double>> sets = {{0.3, 0.4, 0.5}, {0.1, 0.2, 0.3}, {0.5, 0.6, 0.7}};
      for (const auto& set : sets)
        for (int planes : {1, 2, 3, 4, 6}) runs.push_back(run_volume_validation(make_spec(o, planes, set, -1)));
      for (double l : {0.1, 0.3})
        for (int planes : {3, 6}) runs.push_back(run_volume_validation(make_spec(o, planes, {}, l)));
    }
    if (o.json) {
      nlohmann::json j = to_json(runs.front());
      j["format"] = "polydem-volume-validation";
      j["version"] = 1;
      j["seed"] = o.seed;
      j["sphere"] = {{"tessellation", o.sphere}, {"resolution", o.resolution}, {"fit", o.fit},
                     {"vertices", sphere_vertex_count(runs.front().spec.particle.sphere)}};
      if (o.sweep) {
        j["sweep"] = nlohmann::json::array();
        for (std::size_t i = 1; i < runs.size(); ++i) j["sweep"].push_back(to_json(runs[i]));
      }
      std::printf("%s\n", j.dump(2).c_str());
    } else {
      print_table(runs, o);
    }
    return 0;
  };
}

}  // namespace polydem::polygen
