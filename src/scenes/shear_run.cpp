#include "polydem/scenes/shear_run.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <mutex>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>
#include <sys/resource.h>

#include "polydem/io/atomic_file.hpp"
#include "polydem/io/library.hpp"
#include "polydem/io/progress.hpp"
#include "polydem/io/svg_plot.hpp"
#include "polydem/io/vtk_scene.hpp"
#include "polydem/scenes/run_directory.hpp"
#include "polydem/scenes/shear_checkpoint.hpp"
#include "result_fields.hpp"

namespace polydem {

namespace fs = std::filesystem;

namespace {

std::atomic<bool> g_stop{false};

constexpr const char* kRunFormat = "polydem-shear-run";
constexpr int kRunVersion = 2;

std::string stress_tag(double kpa) {
  std::ostringstream os;
  os << "stress_" << kpa << "kpa";
  return os.str();
}

std::vector<SceneOutline> box_outlines(const ShearBox& box, double upper_top, double shift) {
  const Vec3 d(shift, 0, 0);
  return {{d, d + Vec3(box.length, box.width, box.lower_height), 1},
          {Vec3(0, 0, box.lower_height + box.gap), Vec3(box.length, box.width, upper_top), 2}};
}

/// The bodies of a World for the VTK writer (clumps as their member spheres).
std::vector<SceneBody> scene_bodies(const World& w) {
  std::vector<SceneBody> out;
  for (std::uint32_t i = 0; i < w.body_count(); ++i) {
    SceneBody b;
    b.id = i;
    b.pose = w.pose(i);
    b.scale = w.scale(i);
    switch (w.shape_kind(i)) {
      case ShapeKind::polyhedron:
        b.shape = &w.shape(w.shape_of(i));
        out.push_back(b);
        break;
      case ShapeKind::sphere:
        b.sphere_radius = w.sphere_radius(i) / b.scale;
        out.push_back(b);
        break;
      case ShapeKind::clump:
        for (const ClumpMember& m : w.clump_members(i)) {
          SceneBody s = b;
          s.pose.position = b.pose.to_world(b.scale * m.centre);
          s.sphere_radius = m.radius;
          out.push_back(s);
        }
        break;
    }
  }
  return out;
}

void write_world_vtp(const World& w, const ShearBox& box, double upper_top, double shift, const std::string& path) {
  write_scene_vtp(scene_bodies(w), box_outlines(box, upper_top, shift), path);
}

/// The prepared sample's bodies, one CSV row each, for a second code to start
/// from the same sample: centre [m], orientation (w, x, y, z; body principal
/// frame to world), radius [m] (a sphere's own, else the bounding radius),
/// mass [kg] and principal moments [kg m^2]. Written atomically.
void write_sample_csv(const World& w, const std::string& path) {
  AtomicFile file(path);
  std::ostream& out = file.stream();
  out << "body,shape,x_m,y_m,z_m,qw,qx,qy,qz,radius_m,mass_kg,ixx_kg_m2,iyy_kg_m2,izz_kg_m2\n";
  char buf[512];
  for (std::uint32_t i = 0; i < w.body_count(); ++i) {
    if (w.kind(i) != BodyKind::free) continue;
    const ShapeKind k = w.shape_kind(i);
    const char* shape = k == ShapeKind::sphere ? "sphere" : k == ShapeKind::clump ? "clump" : "polyhedron";
    const Vec3 x = w.position(i), in = w.inertia(i);
    const Quat4 q = w.orientation(i);
    const double r = k == ShapeKind::sphere ? w.sphere_radius(i) : w.bounding_radius(i);
    std::snprintf(buf, sizeof buf, "%u,%s,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n", i,
                  shape, x.x(), x.y(), x.z(), q[0], q[1], q[2], q[3], r, w.mass(i), in.x(), in.y(), in.z());
    out << buf;
  }
  file.commit();
}

std::string frame_name(const std::string& tag, const char* kind, std::int64_t n) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "_%06lld.vtp", static_cast<long long>(n));
  return tag + kind + buf;
}

/// Contact force network of the last step: lines between centres (body pairs)
/// or from a centre to the contact point (walls).
void write_force_network(const World& w, const std::string& path) {
  std::vector<ContactRecord> records;
  w.contacts(records);
  std::vector<ForceLine> lines;
  lines.reserve(records.size());
  for (const ContactRecord& c : records) {
    ForceLine l;
    l.from = w.position(c.body_a);
    l.to = c.wall ? c.point : w.position(c.body_b);
    l.force = c.normal_force + c.tangential_force;
    l.normal_force = c.normal_force.norm();
    l.tangential_force = c.tangential_force.norm();
    l.wall = c.wall;
    lines.push_back(l);
  }
  write_force_network_vtp(lines, path);
}

/// The result files of a run, written in full before any replaces an earlier
/// one (io's AtomicFileSet): a write that fails (a full disk) leaves the
/// earlier results whole.
class ResultFiles {
 public:
  std::ostream& add(const std::string& path) { return set_.add(path).stream(); }
  void commit() { set_.commit(); }

 private:
  AtomicFileSet set_;
};

void write_csv(const StressResult& r, const std::string& path, ResultFiles& files) {
  auto& o = files.add(path);
  o.precision(10);
  for (const detail::SeriesColumn& c : detail::kSeriesColumns) o << (&c == detail::kSeriesColumns ? "" : ",") << c.name;
  o << '\n';
  for (const ShearRecord& s : r.series) {
    for (const detail::SeriesColumn& c : detail::kSeriesColumns)
      o << (&c == detail::kSeriesColumns ? "" : ",") << c.value(s);
    o << '\n';
  }
}

constexpr const char* kNominalArea = "nominal L W (shear and normal stress)";
constexpr const char* kCorrectedArea = "corrected W (L - d) (shear and normal stress)";

nlohmann::json curve_json(const CurveFigures& c, const char* area) {
  nlohmann::json j = {{"area", area}};
  detail::put_fields<CurveFigures>(j, c, detail::kCurveFields);
  return j;
}

constexpr const char* kMainFit =
    "main: windowed peak shear stress vs the plate stress over the same window, both on the nominal area L W";
constexpr const char* kCorrectedFit =
    "windowed peak shear stress vs the plate stress over the same window, both on the corrected area W (L - d)";
constexpr const char* kBalanceFit =
    "windowed peak shear stress vs the shear plane's normal stress from the force balance, both on L W";

nlohmann::json fit_json(const MohrCoulombFit& f, const char* sigma) {
  return {{"friction_angle_deg", f.friction_angle_deg}, {"cohesion_kpa", f.cohesion_kpa}, {"r2", f.r2},
          {"points", f.points}, {"normal_stress", sigma}};
}

void write_plots(const ShearRunResult& r, const std::string& dir, ResultFiles& files) {
  Plot curves{"Shear stress vs shear displacement (solid: nominal area L W; dashed: corrected area W (L - d))",
              "shear displacement [mm]", "shear stress [kPa]", {}};
  Plot dil{"Vertical vs shear displacement (+: dilation)", "shear displacement [mm]", "vertical displacement [mm]",
           {}};
  for (const StressResult& t : r.tests) {
    PlotSeries c, cc, d;
    std::ostringstream name;
    name << t.normal_stress_kpa << " kPa";
    c.name = d.name = name.str();
    cc.name = name.str() + " (corrected area)";
    cc.dashed = true;
    for (const ShearRecord& s : t.series) {
      c.x.push_back(1e3 * s.shear_displacement), c.y.push_back(s.shear_stress_kpa);
      cc.x.push_back(1e3 * s.shear_displacement), cc.y.push_back(s.shear_stress_corrected_kpa);
      d.x.push_back(1e3 * s.shear_displacement), d.y.push_back(1e3 * s.vertical_displacement);
    }
    curves.series.push_back(c), curves.series.push_back(cc), dil.series.push_back(d);
  }
  dil.y_from_zero = true;
  if (!curves.series.empty() && !curves.series.front().x.empty()) {
    files.add((fs::path(dir) / "shear_curves.svg").string()) << plot_svg(curves);
    files.add((fs::path(dir) / "dilation.svg").string()) << plot_svg(dil);
  }
  if (!r.has_fit) return;
  Plot mc{"Mohr-Coulomb strength (windowed peak)", "normal stress [kPa]", "shear stress [kPa]", {}};
  PlotSeries pts{"peak, nominal area L W", {}, {}, true, false};
  PlotSeries ptc{"peak, corrected area W (L - d)", {}, {}, true, false};
  PlotSeries ptb{"peak (L W) vs force-balance normal stress", {}, {}, true, false};
  double smax = 0;
  for (const StressResult& t : r.tests) {
    if (!t.failure.empty()) continue;
    pts.x.push_back(t.nominal.normal_stress_at_peak_kpa), pts.y.push_back(t.nominal.peak_shear_stress_kpa);
    ptc.x.push_back(t.corrected.normal_stress_at_peak_kpa), ptc.y.push_back(t.corrected.peak_shear_stress_kpa);
    ptb.x.push_back(t.plane_normal_stress_at_peak_kpa), ptb.y.push_back(t.nominal.peak_shear_stress_kpa);
    smax = std::max({smax, t.nominal.normal_stress_at_peak_kpa, t.corrected.normal_stress_at_peak_kpa,
                     t.plane_normal_stress_at_peak_kpa});
  }
  auto line = [&](const MohrCoulombFit& f, const std::string& name, bool dashed) {
    PlotSeries l;
    char buf[128];
    std::snprintf(buf, sizeof buf, "%s: phi %.1f, c %.1f", name.c_str(), f.friction_angle_deg, f.cohesion_kpa);
    l.name = buf;
    l.dashed = dashed;
    const double k = std::tan(f.friction_angle_deg * M_PI / 180);
    l.x = {0, 1.1 * smax};
    l.y = {f.cohesion_kpa, f.cohesion_kpa + k * 1.1 * smax};
    return l;
  };
  mc.series = {pts, line(r.mohr_coulomb, "fit, nominal area (main)", false), ptc,
               line(r.mohr_coulomb_corrected, "fit, corrected area", true), ptb,
               line(r.mohr_coulomb_force_balance, "fit, force balance", true)};
  files.add((fs::path(dir) / "mohr_coulomb.svg").string()) << plot_svg(mc);
}

nlohmann::json summary_json(const ShearTestSpec* spec, const ShearRunResult& r) {
  nlohmann::json j;
  j["format"] = kRunFormat;
  j["version"] = kRunVersion;
  j["generator"] = "polyshear 0.2.0";
  if (spec) {
    j["scene"] = spec->source;
    if (!spec->overrides.empty()) j["overrides"] = spec->overrides;
    j["library"] = spec->library_path;
    j["contact_law"] = to_string(spec->law);
    j["hold_fraction"] = spec->hold_fraction;
    j["material"] = {{"density", spec->material.density}, {"kn", spec->material.kn},
                     {"kn_ks", spec->material.kn_ks}, {"friction", spec->material.friction}};
    j["box"] = {{"length", spec->box.length}, {"width", spec->box.width},
                {"lower_height", spec->box.lower_height}, {"upper_height", spec->box.upper_height},
                {"gap", spec->box.gap}, {"wall_friction", spec->box_friction.walls},
                {"plate_friction", spec->box_friction.plate}};
    const PreparedSample& s = r.sample_info;
    j["sample"] = {{"particles", s.particles},
                   {"representation", to_string(s.representation)},
                   {"solid_volume_m3", s.solid_volume},
                   {"d50_m", s.d50},
                   {"d_max_m", s.d_max},
                   {"box_width_over_d_max", spec->box.width / s.d_max},
                   {"dt_s", s.dt},
                   {"dt_limit", s.dt_limit},
                   {"placement_scale", s.placement_scale},
                   {"placement_solid_fraction", s.placement_solid_fraction},
                   {"growth_steps", s.growth_steps},
                   {"growth_unbalanced_ratio", s.growth_unbalanced_ratio},
                   {"growth_friction", s.growth_friction},
                   {"height_after_growth_m", s.height},
                   {"void_ratio_after_growth", s.void_ratio},
                   // the sample's solids filling the nominal box L W (h_lower + h_upper)
                   {"void_ratio_of_the_nominal_box", void_ratio_of_box(spec->box, s.solid_volume)},
                   {"preparation_wall_s", s.growth_wall_s}};
  }
  j["tests"] = nlohmann::json::array();
  for (const StressResult& t : r.tests) j["tests"].push_back(detail::stress_result_json(t));
  if (r.has_fit) {
    j["mohr_coulomb"] = fit_json(r.mohr_coulomb, kMainFit);
    j["mohr_coulomb_corrected_area"] = fit_json(r.mohr_coulomb_corrected, kCorrectedFit);
    j["mohr_coulomb_force_balance"] = fit_json(r.mohr_coulomb_force_balance, kBalanceFit);
  }
  j["warnings"] = r.warnings;
  j["wall_s"] = r.wall_s;
  if (r.cpu_s > 0) j["cpu_s"] = r.cpu_s, j["peak_rss_mb"] = r.peak_rss_mb;
  return j;
}

void write_summary(const ShearTestSpec* spec, ShearRunResult& r, const std::string& dir, ResultFiles& files) {
  r.summary_path = (fs::path(dir) / "summary.json").string();
  files.add(r.summary_path) << summary_json(spec, r).dump(2) << "\n";
}

/// The policy of a run directory (RunDirectory) for outputs that need no
/// checkpoints: refused when it holds an earlier run, else made and kept.
void prepare_out_dir(const std::string& dir, bool force) { RunDirectory(dir, force, false).keep(); }

}  // namespace

namespace detail {

std::string series_file_name(double normal_stress_kpa) { return stress_tag(normal_stress_kpa) + ".csv"; }

// The main (nominal-area) peak and residual also stand at the top level,
// where readers of earlier summaries find them; both conventions follow as
// labelled objects.
nlohmann::json stress_result_json(const StressResult& r) {
  nlohmann::json j = {{"stress_area", kNominalArea},
                      {"peak_shear_stress_kpa", r.nominal.peak_shear_stress_kpa},
                      {"peak_shear_displacement_m", r.nominal.peak_shear_displacement_m},
                      {"residual_shear_stress_kpa", r.nominal.residual_shear_stress_kpa},
                      {"stresses_nominal_area", curve_json(r.nominal, kNominalArea)},
                      {"stresses_corrected_area", curve_json(r.corrected, kCorrectedArea)},
                      {"loading", nlohmann::json::object()},
                      {"series", series_file_name(r.normal_stress_kpa)},
                      {"failure", r.failure}};
  put_fields<StressResult>(j, r, kStressFields);
  put_fields<LoadingReport>(j["loading"], r.loading, kLoadingFields);
  return j;
}

StressResult stress_result_from_json(const nlohmann::json& j) {
  StressResult r;
  get_fields<StressResult>(j, r, kStressFields);
  get_fields<CurveFigures>(j.at("stresses_nominal_area"), r.nominal, kCurveFields);
  get_fields<CurveFigures>(j.at("stresses_corrected_area"), r.corrected, kCurveFields);
  get_fields<LoadingReport>(j.at("loading"), r.loading, kLoadingFields);
  r.failure = j.value("failure", "");
  return r;
}

}  // namespace detail

void fit_strength(ShearRunResult& r) {
  std::vector<double> s, t, sc, tc, sb;
  for (const StressResult& x : r.tests) {
    if (!x.failure.empty()) continue;
    s.push_back(x.nominal.normal_stress_at_peak_kpa), t.push_back(x.nominal.peak_shear_stress_kpa);
    sc.push_back(x.corrected.normal_stress_at_peak_kpa), tc.push_back(x.corrected.peak_shear_stress_kpa);
    sb.push_back(x.plane_normal_stress_at_peak_kpa);
  }
  auto lines = [](std::vector<double> x) {  // a line needs two distinct abscissae
    std::sort(x.begin(), x.end());
    return std::unique(x.begin(), x.end()) - x.begin() >= 2;
  };
  std::vector<double> targets;
  for (const StressResult& x : r.tests)
    if (x.failure.empty()) targets.push_back(x.normal_stress_kpa);
  r.has_fit = lines(targets) && lines(s) && lines(sc);
  if (!r.has_fit) return;
  r.mohr_coulomb = fit_mohr_coulomb(s, t);
  r.mohr_coulomb_corrected = fit_mohr_coulomb(sc, tc);
  if (lines(sb)) r.mohr_coulomb_force_balance = fit_mohr_coulomb(sb, t);
}

std::string resume_scene(const std::string& run_dir, std::string* library, std::vector<double>* stresses,
                         std::vector<std::string>* overrides) {
  const RunIdentity id = read_run_identity(run_dir);
  if (library) *library = id.library;
  if (stresses) *stresses = id.stresses;
  if (overrides) *overrides = id.overrides;
  return id.scene;
}

ShearRunResult run_shear_test(const ShearTestSpec& spec, const ShearRunOptions& opt) {
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<double> stresses = spec.normal_stress_kpa;
  if (!opt.stresses.empty()) {
    for (double s : opt.stresses)
      if (std::find(stresses.begin(), stresses.end(), s) == stresses.end()) {
        std::ostringstream os;
        os << spec.source << ": --stress " << s << ": not one of test.normal_stress_kpa";
        throw std::invalid_argument(os.str());
      }
    stresses = opt.stresses;
  }
  if (!opt.resume && !fs::is_regular_file(spec.library_path))
    throw std::invalid_argument(spec.source + ": library.path: " + spec.library_path +
                                ": no such file (scripts/quickstart makes the libraries the bundled samples name; "
                                "polygen generate makes others)");
  // A run that fails before its first checkpoint leaves the directory as it
  // found it (and none when it made it).
  RunDirectory dir(opt.out_dir, opt.force, opt.resume);
  const fs::path ckpt = dir.checkpoints();
  g_stop = false;
  // What the checkpoints belong to: a resume must be the same study.
  dir.bind({fs::absolute(spec.source).lexically_normal().string(),
            fs::absolute(spec.library_path).lexically_normal().string(), stresses, spec.threads, spec.overrides});

  PreparedSample sample;
  const std::string prepared_path = (ckpt / "prepared.ckpt").string();
  if (opt.resume && fs::exists(prepared_path)) {
    sample = load_prepared_sample(prepared_path);
  } else {
    const ParticleLibrary lib = read_library_file(spec.library_path);
    ProgressBar prep_bar("prepare (place, grow, settle)", opt.progress, "steps");
    sample = prepare_sample(spec, lib, [&](const std::string&, std::int64_t done, std::int64_t total) {
      prep_bar.update(static_cast<std::size_t>(done), static_cast<std::size_t>(total));
    });
    prep_bar.finish("prepared");
    save_prepared_sample(sample, prepared_path);
  }
  dir.keep();
  ShearRunResult r;
  if (spec.box.width / sample.d_max < 10) {
    std::ostringstream os;
    os << "box width / d_max = " << spec.box.width / sample.d_max << " (standards ask for at least 10)";
    r.warnings.push_back(os.str());
  }
  if (spec.write_sample_csv) write_sample_csv(sample.world, (fs::path(opt.out_dir) / "prepared.csv").string());
  if (spec.write_vtk)
    // The preparation walls reach far higher (preparation_wall_top); drawn up to d_max above the sample.
    write_world_vtp(sample.world, spec.box, std::min(sample.walls.top, sample.height + sample.d_max), 0,
                    (fs::path(opt.out_dir) / "prepared.vtp").string());

  // Independent normal stresses run side by side as TBB tasks, in an arena of
  // as many threads as run at once, each stress on its share of the scene's
  // threads; each result depends only on its stress and lands in its own slot.
  const int workers = std::max(1, std::min<int>(spec.threads, static_cast<int>(stresses.size())));
  ShearTestSpec per = spec;
  per.threads = std::max(1, spec.threads / workers);
  r.tests.resize(stresses.size());
  ProgressBar bar("load and shear", opt.progress, "permille");
  std::mutex m;
  std::vector<double> fraction(stresses.size(), 0);
  std::vector<std::exception_ptr> errors(stresses.size());
  const auto run_stress = [&](std::size_t k) {
    // Isolated: a thread waiting inside one stress's engine never picks up
    // another stress on top of it.
    tbb::this_task_arena::isolate([&] {
      try {
        const std::string tag = stress_tag(stresses[k]);
        const std::string running = (ckpt / (tag + ".ckpt")).string(), done = (ckpt / (tag + ".done")).string();
        StressRun run;
        if (opt.resume && fs::exists(done)) run = load_stress_run(done);
        else if (opt.resume && fs::exists(running)) run = load_stress_run(running);
        else run = start_normal_stress(per, sample, stresses[k]);
        const auto progress = [&](const std::string& stage, std::int64_t d, std::int64_t n) {
          std::lock_guard lock(m);
          fraction[k] = stage == "load" ? 0.1 * d / std::max<std::int64_t>(n, 1) : 0.1 + 0.9 * d / double(n);
          double sum = 0;
          for (double f : fraction) sum += f;
          bar.update(static_cast<std::size_t>(1000 * sum), 1000 * stresses.size());
        };
        // Pause for a checkpoint every checkpoint_seconds and when asked to
        // stop; a pause changes nothing in the run's state.
        auto last = std::chrono::steady_clock::now();
        const auto pause = [&] {
          return g_stop.load() || std::chrono::duration<double>(std::chrono::steady_clock::now() - last).count() >=
                                      spec.checkpoint_seconds;
        };
        const fs::path vtk = fs::path(opt.out_dir) / "vtk";
        std::function<void(const StressRun&, std::int64_t)> frame;
        if (spec.write_vtk) frame = [&](const StressRun& at, std::int64_t n) {
          fs::create_directories(vtk);
          const double d = at.offset0 + at.result.shear_rate * at.shear_step * sample.dt;
          write_world_vtp(at.world, spec.box, at.walls.top, d, (vtk / frame_name(tag, "", n)).string());
          write_force_network(at.world, (vtk / frame_name(tag, "_forces", n)).string());
        };
        try {
          while (!continue_normal_stress(per, sample, run, progress, pause, frame)) {
            save_stress_run(run, running);
            if (g_stop) throw ShearInterrupted("interrupted");
            last = std::chrono::steady_clock::now();
          }
        } catch (const StageBlowUp& e) {
          // Keep what was measured up to the failure; the other stresses go on.
          run.result.failure = e.what();
          run.stage = StressRun::Stage::done;
        }
        save_stress_run(run, done);
        fs::remove(running);
        if (spec.write_vtk && spec.vtk_every > 0) {
          for (const char* kind : {"", "_forces"}) {
            std::vector<std::pair<double, std::string>> frames;
            for (std::int64_t n = 0; n * spec.vtk_every <= run.shear_steps; ++n)
              frames.emplace_back(n * spec.vtk_every * sample.dt, "vtk/" + frame_name(tag, kind, n));
            write_pvd(frames, (fs::path(opt.out_dir) / (tag + kind + ".pvd")).string());
          }
        }
        r.tests[k] = finish_normal_stress(sample, run, per);
      } catch (...) {
        errors[k] = std::current_exception();
      }
    });
  };
  tbb::task_arena arena(workers);
  arena.execute([&] {
    tbb::parallel_for(
        tbb::blocked_range<std::size_t>(0, stresses.size(), 1),
        [&](const tbb::blocked_range<std::size_t>& range) {
          for (std::size_t k = range.begin(); k != range.end(); ++k) run_stress(k);
        },
        tbb::simple_partitioner());
  });
  for (auto& e : errors)
    if (e) {
      try {
        std::rethrow_exception(e);
      } catch (const ShearInterrupted&) {
        throw ShearInterrupted(opt.out_dir + ": stopped; checkpoints written, continue with --resume");
      }
    }
  bar.finish("sheared");

  ResultFiles files;
  for (const StressResult& t : r.tests) {
    if (!t.failure.empty()) {
      std::ostringstream os;
      os << t.normal_stress_kpa << " kPa failed and is left out of the fits: " << t.failure;
      r.warnings.push_back(os.str());
    }
    if (t.energy_balance_error > 0.05) {
      std::ostringstream os;
      os << t.normal_stress_kpa << " kPa: energy balance error " << t.energy_balance_error
         << " (|change of the mechanical energy - work of the walls + dissipation| over the larger of the "
            "work and the dissipation): the contacts made or lost that share of the energy while shearing "
            "(docs/dynamics.md, \"Contacts\", says where it comes from for each law)";
      r.warnings.push_back(os.str());
    }
    if (t.failure.empty() && t.nominal.peak_shear_displacement_m > (1 - spec.residual_fraction) * spec.max_shear_displacement) {
      std::ostringstream os;
      os << t.normal_stress_kpa << " kPa: the peak window is in the last " << 100 * spec.residual_fraction
         << " % of the shear (at " << 1e3 * t.nominal.peak_shear_displacement_m << " mm of "
         << 1e3 * spec.max_shear_displacement
         << " mm): the curve still rises or is level, so its peak is where the test stopped "
            "(test.max_shear_displacement shears further)";
      r.warnings.push_back(os.str());
    }
    if (t.inertial_number > 1e-3) {
      std::ostringstream os;
      os << t.normal_stress_kpa << " kPa: inertial number " << t.inertial_number
         << " exceeds 1e-3: the test is not quasi-static (lower test.shear_rate)";
      r.warnings.push_back(os.str());
    }
    write_csv(t, (fs::path(opt.out_dir) / detail::series_file_name(t.normal_stress_kpa)).string(), files);
  }
  fit_strength(r);
  write_plots(r, opt.out_dir, files);
  sample.world = World();
  r.sample_info = std::move(sample);
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  {
    rusage ru{};
    if (getrusage(RUSAGE_SELF, &ru) == 0) {
      r.cpu_s = ru.ru_utime.tv_sec + 1e-6 * ru.ru_utime.tv_usec + ru.ru_stime.tv_sec + 1e-6 * ru.ru_stime.tv_usec;
      r.peak_rss_mb = ru.ru_maxrss / 1024.0;  // Linux: kilobytes
    }
  }
  write_summary(&spec, r, opt.out_dir, files);
  files.commit();
  dir.complete();  // the study is complete: its summary replaces the checkpoints
  return r;
}

void request_shear_stop() { g_stop = true; }

ShearRunResult merge_shear_runs(const std::vector<std::string>& dirs, const std::string& out_dir, bool force) {
  ShearRunResult r;
  nlohmann::json first;
  for (const std::string& d : dirs) {
    const fs::path p = fs::path(d) / "summary.json";
    std::ifstream in(p);
    if (!in) throw std::invalid_argument(p.string() + ": cannot open (expected a polyshear run directory)");
    nlohmann::json j;
    try {
      in >> j;
      if (j.at("format") != kRunFormat || j.at("version") != kRunVersion)
        throw std::invalid_argument("not a polyshear run summary of this version");
      for (const auto& t : j.at("tests")) r.tests.push_back(detail::stress_result_from_json(t));
    } catch (const std::exception& e) {
      throw std::invalid_argument(p.string() + ": " + e.what());
    }
    if (first.is_null()) first = j;
    for (const auto& w : j.value("warnings", nlohmann::json::array())) r.warnings.push_back(w.get<std::string>());
  }
  std::sort(r.tests.begin(), r.tests.end(),
            [](const StressResult& a, const StressResult& b) { return a.normal_stress_kpa < b.normal_stress_kpa; });
  prepare_out_dir(out_dir, force);
  fit_strength(r);
  ResultFiles files;
  write_plots(r, out_dir, files);
  nlohmann::json j = summary_json(nullptr, r);
  for (const char* k : {"scene", "library", "contact_law", "hold_fraction", "material", "box", "sample"})
    if (first.contains(k)) j[k] = first[k];
  j["merged_from"] = dirs;
  r.summary_path = (fs::path(out_dir) / "summary.json").string();
  files.add(r.summary_path) << j.dump(2) << "\n";
  files.commit();
  return r;
}

ShearComparison compare_representations(const ShearTestSpec& spec,
                                        const std::vector<std::pair<Representation, std::string>>& libraries,
                                        const ShearRunOptions& options) {
  if (libraries.size() < 2) throw std::invalid_argument("compare: needs at least two representations");
  RunDirectory dir(options.out_dir, options.force, false);
  // Every library is checked before any run, so that a wrong one costs no run.
  for (const auto& [rep, path] : libraries) {
    const ParticleLibrary probe = read_library_file(path);
    if (probe.representation != rep)
      throw std::invalid_argument(path + ": a " + to_string(probe.representation) + " library, given as " +
                                  to_string(rep));
  }
  ShearComparison c;
  for (const auto& [rep, path] : libraries) {
    ShearTestSpec s = spec;
    s.library_path = path;
    ShearRunOptions o = options;
    o.out_dir = (fs::path(options.out_dir) / to_string(rep)).string();
    c.runs.emplace_back(rep, run_shear_test(s, o));
  }
  nlohmann::json j;
  j["format"] = "polydem-shear-comparison";
  j["scene"] = spec.source;
  j["runs"] = nlohmann::json::array();
  std::ostringstream csv;
  csv << "representation,normal_stress_kpa,peak_shear_stress_kpa,residual_shear_stress_kpa,max_dilation_m,"
         "friction_angle_deg,cohesion_kpa,r2\n";
  Plot plot{"Peak strength by particle representation", "normal stress [kPa]", "peak shear stress [kPa]", {}};
  for (const auto& [rep, r] : c.runs) {
    nlohmann::json e = {{"representation", to_string(rep)}, {"run", to_string(rep) + "/summary.json"},
                        {"particles", r.sample_info.particles}};
    PlotSeries pts{to_string(rep), {}, {}, true, false};
    for (const StressResult& t : r.tests) {
      e["peak_shear_stress_kpa"].push_back(t.nominal.peak_shear_stress_kpa);
      e["normal_stress_kpa"].push_back(t.normal_stress_kpa);
      pts.x.push_back(t.normal_stress_kpa), pts.y.push_back(t.nominal.peak_shear_stress_kpa);
      csv << to_string(rep) << ',' << t.normal_stress_kpa << ',' << t.nominal.peak_shear_stress_kpa << ','
          << t.nominal.residual_shear_stress_kpa << ',' << t.max_dilation_m << ','
          << (r.has_fit ? r.mohr_coulomb.friction_angle_deg : NAN) << ','
          << (r.has_fit ? r.mohr_coulomb.cohesion_kpa : NAN) << ',' << (r.has_fit ? r.mohr_coulomb.r2 : NAN) << '\n';
    }
    if (r.has_fit) {
      e["mohr_coulomb"] = fit_json(r.mohr_coulomb, kMainFit);
      e["mohr_coulomb_corrected_area"] = fit_json(r.mohr_coulomb_corrected, kCorrectedFit);
      e["mohr_coulomb_force_balance"] = fit_json(r.mohr_coulomb_force_balance, kBalanceFit);
    }
    j["runs"].push_back(e);
    plot.series.push_back(pts);
    if (r.has_fit) {
      PlotSeries line;
      char buf[96];
      std::snprintf(buf, sizeof buf, "%s: phi %.1f deg", to_string(rep).c_str(), r.mohr_coulomb.friction_angle_deg);
      line.name = buf;
      const double k = std::tan(r.mohr_coulomb.friction_angle_deg * M_PI / 180);
      const double smax = 1.1 * r.tests.back().normal_stress_kpa;
      line.x = {0, smax}, line.y = {r.mohr_coulomb.cohesion_kpa, r.mohr_coulomb.cohesion_kpa + k * smax};
      line.dashed = true;
      plot.series.push_back(line);
    }
  }
  c.table_path = (fs::path(options.out_dir) / "compare.json").string();
  c.plot_path = (fs::path(options.out_dir) / "compare.svg").string();
  AtomicFileSet files;
  files.add(c.table_path).stream() << j.dump(2) << "\n";
  files.add(fs::path(options.out_dir) / "compare.csv").stream() << csv.str();
  files.add(c.plot_path).stream() << plot_svg(plot);
  files.commit();
  dir.keep();
  return c;
}

}  // namespace polydem
