#include "polydem/scenes/trade_study.hpp"

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <stdexcept>

#include "polydem/io/atomic_file.hpp"
#include "polydem/io/svg_plot.hpp"
#include "result_fields.hpp"
#include "toml_file.hpp"

namespace polydem {
namespace fs = std::filesystem;

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = 180.0 / kPi;

// ---------------------------------------------------------------- study file

/// A TOML value as text: strings as they are for polygen (quoted for a scene
/// override), numbers and booleans as TOML writes them.
std::string value_text(const toml::node& n, bool quote_strings) {
  if (const auto s = n.value_exact<std::string>()) return quote_strings ? "\"" + *s + "\"" : *s;
  std::ostringstream os;
  if (n.is_integer()) os << *n.value<std::int64_t>();
  else if (n.is_floating_point()) {
    char buf[32];  // shortest text that reads back as the same double
    const auto end = std::to_chars(buf, buf + sizeof buf, *n.value<double>()).ptr;
    os << std::string(buf, end);
  } else if (n.is_boolean()) os << (*n.value<bool>() ? "true" : "false");
  else if (const toml::array* a = n.as_array()) {
    os << "[";
    for (std::size_t i = 0; i < a->size(); ++i) os << (i ? ", " : "") << value_text(*a->get(i), true);
    os << "]";
  } else {
    throw std::invalid_argument("expected a string, number, boolean or array");
  }
  return os.str();
}

void read_options(const toml::table& t, const std::string& file, const std::string& where, StudyOptions& out) {
  for (const auto& [k, v] : t) {
    const std::string key(k.str());
    if (key != "polygen" && key != "scene")
      throw std::invalid_argument(file + ": " + where + key + ": unknown key (expected polygen or scene)");
    const toml::table* sub = v.as_table();
    if (!sub) throw std::invalid_argument(file + ": " + where + key + ": expected a table of options");
    for (const auto& [ok, ov] : *sub) {
      const std::string name(ok.str());
      try {
        if (key == "polygen") {
          if (name == "seed" || name == "output" || name == "gradation" || name == "o")
            throw std::invalid_argument("set by the study itself");
          out.polygen[name] = value_text(ov, false);
        } else {
          if (name.find('.') == std::string::npos) throw std::invalid_argument("expected section.key");
          out.scene[name] = value_text(ov, true);
        }
      } catch (const std::invalid_argument& e) {
        throw std::invalid_argument(file + ": " + where + key + "." + name + ": " + e.what());
      }
    }
  }
}

std::string slug(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '-') out += c;
    else if (!out.empty() && out.back() != '_') out += '_';
  }
  while (!out.empty() && out.back() == '_') out.pop_back();
  return out.empty() ? "setting" : out;
}

// ---------------------------------------------------------------- one run

struct Job {
  StudyRun run;
  StudyOptions options;
};

StudyOptions merged(const StudyOptions& base, const StudyOptions& over) {
  StudyOptions m = base;
  for (const auto& [k, v] : over.polygen) m.polygen[k] = v;
  for (const auto& [k, v] : over.scene) m.scene[k] = v;
  return m;
}

/// Steepest rise of the plate over a window of 10 % of the displacement [deg].
double dilation_angle(const std::vector<double>& x, const std::vector<double>& h) {
  if (x.size() < 2) return 0;
  const double window = 0.1 * x.back();
  double best = -INFINITY;
  std::size_t j = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    j = std::max(j, i + 1);
    while (j < x.size() && x[j] - x[i] < window) ++j;
    if (j >= x.size()) break;
    best = std::max(best, std::atan2(h[j] - h[i], x[j] - x[i]) * kDeg);
  }
  return std::isfinite(best) ? best : 0;
}

/// Reads the figures of a finished polyshear run directory into `r`; false
/// (with r.failure) when they are missing or the run failed.
bool read_results(const fs::path& run_dir, StudyRun& r) {
  std::ifstream in(run_dir / "summary.json");
  if (!in) {
    r.failure = (run_dir / "summary.json").string() + ": missing";
    return false;
  }
  nlohmann::json j;
  try {
    in >> j;
    const StressResult t = detail::stress_result_from_json(j.at("tests").at(0));
    if (!t.failure.empty()) {
      r.failure = t.failure;
      return false;
    }
    const double sigma = t.normal_stress_kpa;
    r.particles = j.at("sample").at("particles").get<std::size_t>();
    r.dt = j.at("sample").at("dt_s").get<double>();
    r.steps = t.steps;
    r.particle_steps_per_s = t.particle_steps_per_s;
    r.peak_angle_deg = std::atan2(t.nominal.peak_shear_stress_kpa, sigma) * kDeg;
    r.residual_angle_deg = std::atan2(t.nominal.residual_shear_stress_kpa, sigma) * kDeg;
    r.energy_balance_error = t.energy_balance_error;
    r.inertial_number = t.inertial_number;
    const fs::path series = run_dir / detail::series_file_name(t.normal_stress_kpa);
    std::ifstream s(series);
    std::string line;
    std::getline(s, line);
    std::vector<std::string> columns;
    {
      std::stringstream ss(line);
      std::string c;
      while (std::getline(ss, c, ',')) columns.push_back(c);
    }
    const auto col = [&](const char* name) {
      const auto it = std::find(columns.begin(), columns.end(), name);
      if (it == columns.end()) throw std::runtime_error(series.string() + ": no column " + name);
      return static_cast<std::size_t>(it - columns.begin());
    };
    const std::size_t cx = col("shear_displacement_m"), ch = col("vertical_displacement_m");
    const std::size_t ct = col("shear_stress_nominal_kpa"), cs = col("plate_stress_nominal_kpa");
    std::vector<double> x, h, tau, sig;
    while (std::getline(s, line)) {
      std::stringstream ss(line);
      std::string c;
      std::vector<double> v;
      while (std::getline(ss, c, ',')) v.push_back(std::strtod(c.c_str(), nullptr));
      if (v.size() != columns.size()) continue;
      x.push_back(v[cx]), h.push_back(v[ch]), tau.push_back(v[ct]), sig.push_back(v[cs]);
    }
    r.dilation_angle_deg = dilation_angle(x, h);
    // Mobilised angles: tau over the plate stress of the same row, so that a
    // servo still short of (or beyond) the target does not enter the ratio;
    // rows where the plate carries less than half the target are left out.
    double peak = -INFINITY, tau_end = 0, sig_end = 0;
    for (std::size_t i = 0; i < x.size(); ++i) {
      if (sig[i] > 0.5 * sigma) peak = std::max(peak, std::atan2(tau[i], sig[i]) * kDeg);
      if (!x.empty() && x[i] >= 0.8 * x.back()) tau_end += tau[i], sig_end += sig[i];
    }
    r.mobilised_peak_deg = std::isfinite(peak) ? peak : NAN;
    r.mobilised_residual_deg = sig_end > 0 ? std::atan2(tau_end, sig_end) * kDeg : NAN;
    r.loading_converged = t.loading_converged;
  } catch (const std::exception& e) {
    r.failure = (run_dir / "summary.json").string() + ": unreadable (" + e.what() + ")";
    return false;
  }
  return true;
}

void save_cost(const fs::path& path, const StudyRun& r) {
  nlohmann::json j = {{"library_wall_s", r.library_wall_s}, {"wall_s", r.wall_s}, {"cpu_s", r.cpu_s},
                      {"peak_rss_mb", r.peak_rss_mb}};
  AtomicFile f(path);
  f.stream() << j.dump(2) << "\n";
  f.commit();
}

bool load_cost(const fs::path& path, StudyRun& r) {
  std::ifstream in(path);
  if (!in) return false;
  try {
    nlohmann::json j;
    in >> j;
    r.library_wall_s = j.at("library_wall_s").get<double>();
    r.wall_s = j.at("wall_s").get<double>();
    r.cpu_s = j.at("cpu_s").get<double>();
    r.peak_rss_mb = j.at("peak_rss_mb").get<double>();
  } catch (const std::exception&) {
    return false;
  }
  return true;
}

/// A job whose step is running: library, then shear.
struct Running {
  Job* job = nullptr;
  StudyStep::Kind stage = StudyStep::Kind::library;
  std::size_t ticket = 0;
};

StudyStep step_of(const Job& job, StudyStep::Kind kind) {
  const fs::path d(job.run.dir);
  StudyStep s;
  s.kind = kind;
  s.seed = job.run.seed;
  s.options = job.options;
  s.library = (d / "library.polylib").string();
  s.run_dir = (d / "run").string();
  s.log = (d / "log.txt").string();
  return s;
}

/// What a run was made with (both steps, as the launcher describes them),
/// kept in its directory: a run is reused only for the same options.
std::string command_text(const TradeStudySpec& spec, const StudyLauncher& launcher, const Job& job) {
  return launcher.describe(spec, step_of(job, StudyStep::Kind::library)) +
         launcher.describe(spec, step_of(job, StudyStep::Kind::shear));
}

std::string file_text(const fs::path& path) {
  std::ifstream in(path);
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

// ---------------------------------------------------------------- summary

StudyStat stat(const std::vector<double>& v) {
  StudyStat s;
  s.n = static_cast<int>(v.size());
  if (v.empty()) return s;
  for (double x : v) s.mean += x;
  s.mean /= v.size();
  if (v.size() > 1) {
    double q = 0;
    for (double x : v) q += (x - s.mean) * (x - s.mean);
    s.sd = std::sqrt(q / (v.size() - 1));
  }
  return s;
}

double standard_error(const StudyStat& a, const StudyStat& b) {
  if (a.n == 0 || b.n == 0) return NAN;
  return std::sqrt(a.sd * a.sd / a.n + b.sd * b.sd / b.n);
}

std::string f(double x, int prec) {
  if (!std::isfinite(x)) return "-";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", prec, x);
  return buf;
}

std::string pm(const StudyStat& s, int prec) {
  if (s.n == 0) return "-";
  return f(s.mean, prec) + (s.n > 1 ? " ± " + f(s.sd, prec) : "");
}

std::string g(double x) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.3g", x);
  return buf;
}

}  // namespace

// ---------------------------------------------------------------- reading

TradeStudySpec read_trade_study(const std::string& path) {
  toml::table root = parse_toml_file(path, "study");
  const auto fail = [&](const std::string& key, const std::string& what) {
    throw std::invalid_argument(path + ": " + key + ": " + what);
  };
  for (const auto& [k, v] : root) {
    const std::string key(k.str());
    if (key != "title" && key != "study" && key != "reference" && key != "knob")
      fail(key, "unknown key (expected title, [study], [reference], [[knob]])");
  }
  TradeStudySpec s;
  s.source = path;
  s.title = root["title"].value_or(std::string("trade study"));
  const fs::path here = fs::path(path).parent_path();
  const toml::table* st = root["study"].as_table();
  if (!st) fail("study", "missing table [study]");
  for (const auto& [k, v] : *st) {
    const std::string key(k.str());
    if (key != "scene" && key != "gradation" && key != "seeds" && key != "normal_stress_kpa")
      fail("study." + key, "unknown key (expected scene, gradation, seeds, normal_stress_kpa)");
  }
  const auto file = [&](const char* key) {
    const auto v = (*st)[key].value<std::string>();
    if (!v || v->empty()) fail(std::string("study.") + key, "expected a file name");
    fs::path p(*v);
    if (p.is_relative()) p = here / p;
    if (!fs::is_regular_file(p)) fail(std::string("study.") + key, p.string() + ": no such file");
    return p.lexically_normal().string();
  };
  s.scene = file("scene");
  s.gradation = file("gradation");
  if (const toml::node* n = st->get("normal_stress_kpa")) {
    const auto v = n->value<double>();
    if (!v || !(*v > 0) || !std::isfinite(*v) || *v > 1e6)
      fail("study.normal_stress_kpa", "expected a positive stress up to 1e6 [kPa]");
    s.normal_stress_kpa = *v;
  }
  const toml::array* seeds = (*st)["seeds"].as_array();
  if (!seeds || seeds->empty()) fail("study.seeds", "expected a non-empty array of seeds");
  for (const auto& e : *seeds) {
    const auto v = e.value<std::int64_t>();
    if (!v || *v < 0) fail("study.seeds", "expected non-negative integers");
    s.seeds.push_back(static_cast<std::uint64_t>(*v));
  }
  if (const toml::table* r = root["reference"].as_table()) read_options(*r, path, "reference.", s.reference);
  const toml::array* knobs = root["knob"].as_array();
  if (!knobs || knobs->empty()) fail("knob", "expected at least one [[knob]]");
  std::set<std::string> names;
  for (std::size_t i = 0; i < knobs->size(); ++i) {
    const toml::table* kt = knobs->get(i)->as_table();
    const std::string where = "knob[" + std::to_string(i) + "]";
    if (!kt) fail(where, "expected a table");
    StudyKnob k;
    k.name = (*kt)["name"].value_or(std::string());
    if (k.name.empty()) fail(where + ".name", "expected the knob's name");
    if (!names.insert(k.name).second) fail(where + ".name", "'" + k.name + "' appears twice");
    k.finest = (*kt)["finest"].value_or(std::string());
    const toml::array* settings = (*kt)["setting"].as_array();
    if (!settings || settings->size() < 2) fail(where + ".setting", "expected at least two [[knob.setting]]");
    std::set<std::string> labels;
    int references = 0;
    for (std::size_t j = 0; j < settings->size(); ++j) {
      const toml::table* t = settings->get(j)->as_table();
      const std::string w = where + ".setting[" + std::to_string(j) + "]";
      if (!t) fail(w, "expected a table");
      StudySetting set;
      toml::table opts;
      for (const auto& [sk, sv] : *t) {
        const std::string key(sk.str());
        if (key == "label") set.label = sv.value_or(std::string());
        else if (key == "reference") set.reference = sv.value_or(false);
        else if (key == "polygen" || key == "scene") opts.insert(sk, sv);
        else fail(w + "." + key, "unknown key (expected label, reference, polygen, scene)");
      }
      if (set.label.empty()) fail(w + ".label", "expected the setting's label");
      if (!labels.insert(set.label).second) fail(w + ".label", "'" + set.label + "' appears twice");
      read_options(opts, path, w + ".", set.options);
      if (set.reference && (!set.options.polygen.empty() || !set.options.scene.empty()))
        fail(w, "the reference setting takes the [reference] options only");
      references += set.reference;
      k.settings.push_back(std::move(set));
    }
    if (references > 1) fail(where, "more than one reference setting");
    if (k.finest.empty()) fail(where + ".finest", "expected the label of the setting to compare with");
    if (!labels.count(k.finest)) fail(where + ".finest", "'" + k.finest + "' is not one of its settings");
    s.knobs.push_back(std::move(k));
  }
  return s;
}

// ---------------------------------------------------------------- running

TradeStudyResult run_trade_study(const TradeStudySpec& spec, const TradeStudyOptions& opt, StudyLauncher& launcher) {
  const auto t0 = std::chrono::steady_clock::now();
  if (opt.jobs < 1) throw std::invalid_argument("--jobs " + std::to_string(opt.jobs) + ": expected at least 1");
  for (const std::string& name : opt.only)
    if (std::none_of(spec.knobs.begin(), spec.knobs.end(), [&](const StudyKnob& k) { return k.name == name; }))
      throw std::invalid_argument(spec.source + ": --knob " + name + ": no such knob");
  const fs::path out(opt.out_dir);
  fs::create_directories(out / "runs");

  // One job per (setting, seed); the reference setting's runs are shared.
  std::vector<Job> jobs;
  const auto add = [&](const std::string& knob, const StudySetting& set, const std::string& dir) {
    for (std::uint64_t seed : spec.seeds) {
      const std::string d = (out / "runs" / dir / ("seed-" + std::to_string(seed))).string();
      if (std::any_of(jobs.begin(), jobs.end(), [&](const Job& j) { return j.run.dir == d; })) continue;
      Job j;
      j.run.knob = knob, j.run.label = set.label, j.run.seed = seed, j.run.dir = d;
      j.options = merged(spec.reference, set.options);
      jobs.push_back(std::move(j));
    }
  };
  for (const StudyKnob& k : spec.knobs) {
    if (!opt.only.empty() && std::find(opt.only.begin(), opt.only.end(), k.name) == opt.only.end()) continue;
    for (const StudySetting& s : k.settings)
      add(s.reference ? "reference" : k.name, s, s.reference ? "reference" : slug(k.name) + "/" + slug(s.label));
  }

  // Reuse finished runs; run the rest, opt.jobs at a time.
  std::vector<Job*> todo;
  // A run with a summary is finished, also when a stress failed in it (the
  // failure is its result); one without (killed, crashed) runs again.
  for (Job& j : jobs) {
    const fs::path d(j.run.dir);
    const bool same = !fs::exists(d / "command.txt") || file_text(d / "command.txt") == command_text(spec, launcher, j);
    if (same && fs::exists(d / "run" / "summary.json")) {
      if (!load_cost(d / "cost.json", j.run)) j.run.wall_s = j.run.cpu_s = j.run.peak_rss_mb = NAN;
      j.run.ok = read_results(d / "run", j.run);
      continue;
    }
    todo.push_back(&j);
  }
  std::size_t next = 0, done = jobs.size() - todo.size();
  std::vector<Running> running;
  const auto start = [&](Running& r) {
    Job& j = *r.job;
    const fs::path d(j.run.dir);
    if (r.stage == StudyStep::Kind::library) {
      fs::create_directories(d);
      fs::remove(d / "log.txt");
      fs::remove(d / "library.polylib");
      fs::remove_all(d / "run");
      AtomicFile command(d / "command.txt");
      command.stream() << command_text(spec, launcher, j);
      command.commit();
    }
    r.ticket = launcher.start(spec, step_of(j, r.stage));
  };
  while (next < todo.size() || !running.empty()) {
    while (running.size() < static_cast<std::size_t>(opt.jobs) && next < todo.size()) {
      running.push_back({todo[next++], StudyStep::Kind::library, 0});
      start(running.back());
    }
    // Whichever step ends first.
    const StudyStepEnd fin = launcher.wait_any();
    const auto it =
        std::find_if(running.begin(), running.end(), [&](const Running& r) { return r.ticket == fin.ticket; });
    if (it == running.end()) throw std::runtime_error("trade study: the launcher ended a step it was not given");
    StudyRun& run = it->job->run;
    const std::string log = (fs::path(run.dir) / "log.txt").string();
    bool finished = false;
    const bool summary =
        it->stage == StudyStep::Kind::shear && fs::exists(fs::path(run.dir) / "run" / "summary.json");
    if (!fin.succeeded && !summary) {
      run.failure = fin.how + " (" + log + ")";
      finished = true;
    } else if (it->stage == StudyStep::Kind::library) {
      run.library_wall_s = fin.wall_s;
      it->stage = StudyStep::Kind::shear;
      start(*it);
    } else {
      run.wall_s = fin.wall_s, run.cpu_s = fin.cpu_s, run.peak_rss_mb = fin.peak_rss_mb;
      save_cost(fs::path(run.dir) / "cost.json", run);
      run.ok = read_results(fs::path(run.dir) / "run", run);
      finished = true;
    }
    if (finished) {
      ++done;
      if (opt.progress)
        std::fprintf(stderr, "study: %zu/%zu %s / %s / seed %llu: %s\n", done, jobs.size(), run.knob.c_str(),
                     run.label.c_str(), static_cast<unsigned long long>(run.seed),
                     run.ok ? (f(run.wall_s, 1) + " s, peak " + f(run.mobilised_peak_deg, 1) + " deg").c_str()
                            : run.failure.c_str());
      running.erase(it);
    }
  }

  // Rows: one per (knob, setting), compared with the knob's finest setting.
  TradeStudyResult res;
  for (const Job& j : jobs) res.runs.push_back(j.run);
  const auto runs_of = [&](const StudySetting& s, const StudyKnob& k) {
    std::vector<const StudyRun*> v;
    for (const StudyRun& r : res.runs)
      if (s.reference ? r.knob == "reference" : r.knob == k.name && r.label == s.label) v.push_back(&r);
    return v;
  };
  for (const StudyKnob& k : spec.knobs) {
    if (!opt.only.empty() && std::find(opt.only.begin(), opt.only.end(), k.name) == opt.only.end()) continue;
    std::vector<StudyRow> rows;
    for (const StudySetting& s : k.settings) {
      StudyRow row;
      row.knob = k.name, row.label = s.label, row.reference = s.reference, row.finest = s.label == k.finest;
      std::vector<double> wall, cpu, rss, ps, peak, res_, dil, en, inertial;
      for (const StudyRun* r : runs_of(s, k)) {
        ++row.runs;
        if (!r->ok) {
          ++row.failed;
          continue;
        }
        if (row.particles == 0) row.particles = r->particles;
        wall.push_back(r->wall_s), cpu.push_back(r->cpu_s), rss.push_back(r->peak_rss_mb);
        ps.push_back(r->particle_steps_per_s), peak.push_back(r->mobilised_peak_deg);
        res_.push_back(r->mobilised_residual_deg), dil.push_back(r->dilation_angle_deg);
        row.loaded += r->loading_converged;
        en.push_back(r->energy_balance_error), inertial.push_back(r->inertial_number);
      }
      row.wall_s = stat(wall), row.cpu_s = stat(cpu), row.peak_rss_mb = stat(rss);
      row.particle_steps_per_s = stat(ps), row.peak = stat(peak), row.residual = stat(res_);
      row.dilation = stat(dil), row.energy = stat(en), row.inertial_number = stat(inertial);
      rows.push_back(row);
    }
    const auto fin = std::find_if(rows.begin(), rows.end(), [](const StudyRow& r) { return r.finest; });
    for (StudyRow& r : rows) {
      r.d_peak = r.peak.mean - fin->peak.mean, r.se_peak = standard_error(r.peak, fin->peak);
      r.d_residual = r.residual.mean - fin->residual.mean, r.se_residual = standard_error(r.residual, fin->residual);
      r.d_dilation = r.dilation.mean - fin->dilation.mean, r.se_dilation = standard_error(r.dilation, fin->dilation);
      if (r.peak.n == 0 || fin->peak.n == 0) r.d_peak = r.d_residual = r.d_dilation = NAN;
    }
    res.rows.insert(res.rows.end(), rows.begin(), rows.end());
  }

  // tradeoff.csv and runs.csv: every figure; tradeoff.md: the tables; all
  // replaced together.
  AtomicFileSet files;
  {
    std::ostringstream csv;
    csv << "knob,setting,reference,finest,runs,failed,loaded,particles,wall_s,wall_s_sd,cpu_s,peak_rss_mb,"
           "particle_steps_per_s,peak_angle_deg,peak_angle_sd,residual_angle_deg,residual_angle_sd,"
           "dilation_angle_deg,dilation_angle_sd,energy_balance_error,d_peak_deg,se_peak_deg,d_residual_deg,"
           "se_residual_deg,d_dilation_deg,se_dilation_deg,inertial_number\n";
    csv.precision(6);
    for (const StudyRow& r : res.rows)
      csv << r.knob << ",\"" << r.label << "\"," << r.reference << "," << r.finest << "," << r.runs << ","
          << r.failed << "," << r.loaded << "," << r.particles << "," << r.wall_s.mean << "," << r.wall_s.sd << "," << r.cpu_s.mean
          << "," << r.peak_rss_mb.mean << "," << r.particle_steps_per_s.mean << "," << r.peak.mean << ","
          << r.peak.sd << "," << r.residual.mean << "," << r.residual.sd << "," << r.dilation.mean << ","
          << r.dilation.sd << "," << r.energy.mean << "," << r.d_peak << "," << r.se_peak << "," << r.d_residual
          << "," << r.se_residual << "," << r.d_dilation << "," << r.se_dilation << "," << r.inertial_number.mean
          << "\n";
    res.csv_path = (out / "tradeoff.csv").string();
    files.add(res.csv_path).stream() << csv.str();
  }
  {
    std::ostringstream csv;
    csv << "knob,setting,seed,ok,particles,dt_s,steps,library_wall_s,wall_s,cpu_s,peak_rss_mb,"
           "particle_steps_per_s,loading_converged,peak_angle_deg,residual_angle_deg,mobilised_peak_deg,"
           "mobilised_residual_deg,dilation_angle_deg,energy_balance_error,inertial_number,failure\n";
    csv.precision(6);
    for (const StudyRun& r : res.runs)
      csv << r.knob << ",\"" << r.label << "\"," << r.seed << "," << r.ok << "," << r.particles << "," << r.dt << ","
          << r.steps << "," << r.library_wall_s << "," << r.wall_s << "," << r.cpu_s << "," << r.peak_rss_mb << ","
          << r.particle_steps_per_s << "," << r.loading_converged << "," << r.peak_angle_deg << ","
          << r.residual_angle_deg << "," << r.mobilised_peak_deg << "," << r.mobilised_residual_deg << ","
          << r.dilation_angle_deg << "," << r.energy_balance_error << "," << r.inertial_number << ",\"" << r.failure
          << "\"\n";
    files.add(out / "runs.csv").stream() << csv.str();
  }
  std::ostringstream md;
  md << "# " << spec.title << "\n\n"
     << "Study file `" << spec.source << "`, scene `" << spec.scene << "`, gradation `" << spec.gradation
     << "`, normal stress " << spec.normal_stress_kpa << " kPa, seeds";
  for (std::uint64_t s : spec.seeds) md << " " << s;
  md << "; " << opt.jobs << " runs side by side. Angles in degrees as mean ± seed-to-seed standard deviation; "
     << "Δ: difference of the means from the knob's finest setting (marked *), with its standard error "
     << "sqrt(sd²/n + sd_f²/n_f) in brackets. Peak and residual φ: mobilised friction angles, atan(τ / σ) with σ "
     << "the plate stress of the same row (residual: the last 20 % of the displacement); dilation ψ: the steepest "
     << "rise of the plate over 10 % of the displacement. Loaded: runs whose servo met its tolerance before "
     << "shearing. I: the shear's inertial number (v / h) d50 sqrt(ρ / σ). Cost: polyshear's wall time, CPU time, peak memory, particle-steps per wall second.\n";
  for (const StudyKnob& k : spec.knobs) {
    if (!opt.only.empty() && std::find(opt.only.begin(), opt.only.end(), k.name) == opt.only.end()) continue;
    md << "\n## " << k.name << "\n\n"
       << "| setting | particles | I | loaded | wall [s] | CPU [s] | memory [MB] | particle-steps/s | peak φ | "
          "residual φ | dilation ψ | energy error | Δ peak | Δ residual | Δ dilation |\n"
       << "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
    Plot plot{k.name + ": cost vs difference from the finest setting", "CPU time per run [s]",
              "|peak friction angle - finest| [deg]", {}};
    for (const StudyRow& r : res.rows) {
      if (r.knob != k.name) continue;
      md << "| " << r.label << (r.finest ? " *" : "") << (r.reference ? " (reference)" : "");
      if (r.failed) md << " (" << r.failed << " of " << r.runs << " failed)";
      md << " | " << r.particles << " | " << g(r.inertial_number.mean) << " | " << r.loaded << "/" << r.runs - r.failed << " | " << pm(r.wall_s, 1) << " | " << f(r.cpu_s.mean, 1) << " | "
         << f(r.peak_rss_mb.mean, 0) << " | " << g(r.particle_steps_per_s.mean) << " | " << pm(r.peak, 1) << " | "
         << pm(r.residual, 1) << " | " << pm(r.dilation, 1) << " | " << g(r.energy.mean) << " | "
         << (r.finest ? "-" : f(r.d_peak, 1) + " (" + f(r.se_peak, 1) + ")") << " | "
         << (r.finest ? "-" : f(r.d_residual, 1) + " (" + f(r.se_residual, 1) + ")") << " | "
         << (r.finest ? "-" : f(r.d_dilation, 1) + " (" + f(r.se_dilation, 1) + ")") << " |\n";
      PlotSeries pt{r.label, {r.cpu_s.mean}, {std::fabs(r.d_peak)}, true, false};
      if (r.finest) pt.y = {0.0};
      plot.series.push_back(pt);
    }
    const std::string svg = (out / ("tradeoff_" + slug(k.name) + ".svg")).string();
    files.add(svg).stream() << plot_svg(plot);
    res.plot_paths.push_back(svg);
  }
  std::size_t failed = 0;
  for (const StudyRun& r : res.runs) failed += !r.ok;
  if (failed) {
    md << "\n## Failed runs\n\n";
    for (const StudyRun& r : res.runs)
      if (!r.ok) md << "- " << r.knob << " / " << r.label << " / seed " << r.seed << ": " << r.failure << "\n";
  }
  res.table_path = (out / "tradeoff.md").string();
  files.add(res.table_path).stream() << md.str();
  files.commit();
  res.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return res;
}

}  // namespace polydem
