
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "polydem/scenes/shear_test_spec.hpp"
#include "toml_file.hpp"

namespace polydem {
namespace {

/// Levenshtein distance (keys are short).
std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

class Reader {
 public:
  explicit Reader(std::string file) : file_(std::move(file)) {}

  [[noreturn]] void fail(const std::string& key, const std::string& what) const {
    throw std::invalid_argument(file_ + ": " + key + ": " + what);
  }

  void check_keys(const toml::table& t, const std::string& prefix, const std::set<std::string>& allowed) const {
    for (const auto& [k, v] : t) {
      const std::string key(k.str());
      if (allowed.count(key)) continue;
      std::string nearest;
      std::size_t best = SIZE_MAX;
      for (const auto& a : allowed) {
        const std::size_t d = edit_distance(key, a);
        if (d < best) best = d, nearest = a;
      }
      std::ostringstream os;
      os << "unknown key";
      if (best <= std::max<std::size_t>(2, key.size() / 3)) os << " (did you mean '" << prefix << nearest << "'?)";
      os << " (expected one of:";
      for (const auto& a : allowed) os << " " << a;
      os << ")";
      fail(prefix + key, os.str());
    }
  }

  const toml::table* table(const toml::table& root, const std::string& name, bool required) const {
    const toml::node* n = root.get(name);
    if (!n) {
      if (required) fail(name, "missing table [" + name + "]");
      return nullptr;
    }
    if (!n->is_table()) fail(name, "expected a table [" + name + "]");
    return n->as_table();
  }

  double number(const toml::table& t, const std::string& prefix, const std::string& key, double fallback,
                double lo, double hi, bool lo_open = false, bool hi_open = false) const {
    const toml::node* n = t.get(key);
    if (!n) return fallback;
    double v;
    if (auto d = n->value<double>()) {
      v = *d;
    } else {
      fail(prefix + key, "expected a number");
    }
    if (!std::isfinite(v) || v > hi || v < lo || (lo_open && v == lo) || (hi_open && v == hi)) {
      std::ostringstream os;
      os << "value " << v << " out of range: expected " << (lo_open ? "(" : "[") << lo << ", " << hi
         << (hi_open ? ")" : "]");
      fail(prefix + key, os.str());
    }
    return v;
  }

  int integer(const toml::table& t, const std::string& prefix, const std::string& key, int fallback, std::int64_t lo,
              std::int64_t hi) const {
    const toml::node* n = t.get(key);
    if (!n) return fallback;
    const auto v = n->value_exact<std::int64_t>();
    if (!v || *v < lo || *v > hi) {
      std::ostringstream os;
      os << "expected an integer in [" << lo << ", " << hi << "]";
      fail(prefix + key, os.str());
    }
    return static_cast<int>(*v);
  }

  StageDamping damping(const toml::table& t, const std::string& prefix, StageDamping d) const {
    d.local = number(t, prefix, "local_damping", d.local, 0, 1, false, true);
    d.restitution = number(t, prefix, "restitution", d.restitution, 0, 1, true);
    return d;
  }

 private:
  std::string file_;
};

/// Puts each "section.key=value" into root, replacing what the file says; the
/// value is TOML (a number, "string", true/false or [array]).
void apply_overrides(toml::table& root, const std::vector<std::string>& overrides) {
  for (const std::string& o : overrides) {
    const std::size_t eq = o.find('='), dot = o.find('.');
    if (eq == std::string::npos || dot == std::string::npos || dot == 0 || dot + 1 >= eq || eq + 1 >= o.size())
      throw std::invalid_argument("--set " + o + ": expected SECTION.KEY=VALUE, e.g. time.safety=0.2");
    const std::string section = o.substr(0, dot), key = o.substr(dot + 1, eq - dot - 1), value = o.substr(eq + 1);
    toml::table parsed;
    try {
      parsed = toml::parse("v = " + value);
    } catch (const toml::parse_error& e) {
      throw std::invalid_argument("--set " + o + ": the value is not TOML (a number, \"string\", true/false or "
                                  "[array]): " + std::string(e.description()));
    }
    toml::node* t = root.get(section);
    if (!t) t = &root.insert_or_assign(section, toml::table{}).first->second;
    if (!t->is_table()) throw std::invalid_argument("--set " + o + ": '" + section + "' is not a table");
    t->as_table()->insert_or_assign(key, std::move(*parsed.get("v")));
  }
}

}  // namespace

ShearTestSpec read_shear_test_spec(const std::string& path, const std::vector<std::string>& overrides) {
  toml::table root = parse_toml_file(path, "scene");
  apply_overrides(root, overrides);
  const Reader r(path);
  r.check_keys(root, "", {"library", "box", "material", "contact", "test", "packing", "growth", "loading", "shear",
                          "time", "output"});
  ShearTestSpec s;
  s.source = path;
  s.overrides = overrides;
  const double inf = INFINITY;

  const toml::table* lib = r.table(root, "library", true);
  r.check_keys(*lib, "library.", {"path"});
  const auto lp = (*lib)["path"].value<std::string>();
  if (!lp || lp->empty()) r.fail("library.path", "expected the particle library file name");
  std::filesystem::path p(*lp);
  if (p.is_relative()) p = std::filesystem::path(path).parent_path() / p;
  s.library_path = p.lexically_normal().string();

  if (const toml::table* b = r.table(root, "box", false)) {
    r.check_keys(*b, "box.", {"length", "width", "lower_height", "upper_height", "gap", "wall_friction",
                              "plate_friction"});
    s.box.length = r.number(*b, "box.", "length", s.box.length, 0, inf, true);
    s.box.width = r.number(*b, "box.", "width", s.box.width, 0, inf, true);
    s.box.lower_height = r.number(*b, "box.", "lower_height", s.box.lower_height, 0, inf, true);
    s.box.upper_height = r.number(*b, "box.", "upper_height", s.box.upper_height, 0, inf, true);
    s.box.gap = r.number(*b, "box.", "gap", s.box.gap, 0, inf);
    s.box_friction.walls = r.number(*b, "box.", "wall_friction", s.box_friction.walls, 0, 10);
    s.box_friction.plate = r.number(*b, "box.", "plate_friction", s.box_friction.plate, 0, 10);
  }
  if (const toml::table* m = r.table(root, "material", false)) {
    r.check_keys(*m, "material.", {"density", "kn", "kn_ks", "friction"});
    s.material.density = r.number(*m, "material.", "density", s.material.density, 0, inf, true);
    s.material.kn = r.number(*m, "material.", "kn", s.material.kn, 0, inf, true);
    s.material.kn_ks = r.number(*m, "material.", "kn_ks", s.material.kn_ks, 0, inf, true);
    s.material.friction = r.number(*m, "material.", "friction", s.material.friction, 0, 10);
  }
  if (const toml::table* c = r.table(root, "contact", false)) {
    r.check_keys(*c, "contact.", {"law", "gravity", "volume_calibration", "hold_fraction"});
    if (const toml::node* n = c->get("volume_calibration")) {
      const auto v = n->value<std::string>();
      if (!v) r.fail("contact.volume_calibration", "expected a string: " + enum_choices(kVolumeCalibrationNames));
      try {
        s.volume_calibration = parse_volume_calibration(*v);
      } catch (const std::invalid_argument& e) {
        r.fail("contact.volume_calibration", e.what());
      }
    }
    if (const toml::node* n = c->get("law")) {
      const auto v = n->value<std::string>();
      if (!v) r.fail("contact.law", "expected a string: " + enum_choices(kContactLawNames));
      try {
        s.law = parse_contact_law(*v);
      } catch (const std::invalid_argument& e) {
        r.fail("contact.law", e.what());
      }
    }
    s.gravity = r.number(*c, "contact.", "gravity", s.gravity, 0, 1e3);
    s.hold_fraction = r.number(*c, "contact.", "hold_fraction", s.hold_fraction, 0, 1);
  }
  if (const toml::table* t = r.table(root, "test", false)) {
    r.check_keys(*t, "test.", {"normal_stress_kpa", "shear_rate", "target_inertial_number", "max_shear_displacement",
                               "peak_window", "residual_fraction"});
    if (const toml::node* n = t->get("normal_stress_kpa")) {
      const toml::array* a = n->as_array();
      if (!a || a->empty()) r.fail("test.normal_stress_kpa", "expected a non-empty array of stresses [kPa]");
      s.normal_stress_kpa.clear();
      for (const auto& e : *a) {
        const auto v = e.value<double>();
        if (!v || !(*v > 0) || !std::isfinite(*v) || *v > 1e6)
          r.fail("test.normal_stress_kpa", "expected positive numbers up to 1e6 [kPa]");
        s.normal_stress_kpa.push_back(*v);
      }
    }
    s.shear_rate = r.number(*t, "test.", "shear_rate", s.shear_rate, 0, 100);
    s.target_inertial_number = r.number(*t, "test.", "target_inertial_number", s.target_inertial_number, 0, 1, true);
    s.max_shear_displacement = r.number(*t, "test.", "max_shear_displacement", s.max_shear_displacement, 0, inf, true);
    s.peak_window = r.number(*t, "test.", "peak_window", s.peak_window, 0, inf, true);
    s.residual_fraction = r.number(*t, "test.", "residual_fraction", s.residual_fraction, 0, 1, true);
  }
  if (s.peak_window > s.max_shear_displacement) {
    std::ostringstream os;
    os << "value " << s.peak_window << " exceeds test.max_shear_displacement = " << s.max_shear_displacement
       << ": expected a window inside the shear displacement [m]";
    r.fail("test.peak_window", os.str());
  }
  if (const toml::table* k = r.table(root, "packing", false)) {
    r.check_keys(*k, "packing.", {"initial_scale", "attempts", "seed", "height_factor"});
    s.initial_scale = r.number(*k, "packing.", "initial_scale", s.initial_scale, 0, 1, true);
    s.placement_attempts = r.integer(*k, "packing.", "attempts", s.placement_attempts, 1, 1000000000);
    s.placement_height_factor = r.number(*k, "packing.", "height_factor", s.placement_height_factor, 1, 100);
    if (const toml::node* n = k->get("seed")) {
      const auto v = n->value<std::int64_t>();
      if (!v || *v < 0) r.fail("packing.seed", "expected a non-negative integer");
      s.seed = static_cast<std::uint64_t>(*v);
    }
  }
  if (const toml::table* g = r.table(root, "growth", false)) {
    r.check_keys(*g, "growth.", {"steps", "settle_unbalanced_ratio", "settle_kinetic_ratio", "max_settle_steps", "relax_steps", "local_damping",
                              "restitution", "friction"});
    s.growth_steps = r.integer(*g, "growth.", "steps", s.growth_steps, 1, 100000000);
    s.settle_unbalanced_ratio = r.number(*g, "growth.", "settle_unbalanced_ratio", s.settle_unbalanced_ratio, 0, 1, true);
    s.settle_kinetic_ratio = r.number(*g, "growth.", "settle_kinetic_ratio", s.settle_kinetic_ratio, 0, 1, true);
    s.max_settle_steps = r.integer(*g, "growth.", "max_settle_steps", s.max_settle_steps, 0, 100000000);
    s.relax_steps = r.integer(*g, "growth.", "relax_steps", s.relax_steps, 0, 100000000);
    s.growth_damping = r.damping(*g, "growth.", s.growth_damping);
    if (g->contains("friction")) s.growth_friction = r.number(*g, "growth.", "friction", 0, 0, inf);
  }
  if (const toml::table* l = r.table(root, "loading", false)) {
    r.check_keys(*l, "loading.", {"servo_alpha", "tolerance", "hold_steps", "max_steps", "velocity_fraction",
                                  "horizontal_fraction", "local_damping", "restitution"});
    s.servo_alpha = r.number(*l, "loading.", "servo_alpha", s.servo_alpha, 0, 1, true);
    s.servo_tolerance = r.number(*l, "loading.", "tolerance", s.servo_tolerance, 0, 1, true);
    s.servo_hold_steps = r.integer(*l, "loading.", "hold_steps", s.servo_hold_steps, 1, 100000000);
    s.max_loading_steps = r.integer(*l, "loading.", "max_steps", s.max_loading_steps, 1, 1000000000);
    s.loading_velocity_fraction =
        r.number(*l, "loading.", "velocity_fraction", s.loading_velocity_fraction, 0, inf, true);
    s.loading_horizontal_fraction =
        r.number(*l, "loading.", "horizontal_fraction", s.loading_horizontal_fraction, 0, inf, true);
    s.loading_damping = r.damping(*l, "loading.", s.loading_damping);
  }
  if (const toml::table* h = r.table(root, "shear", false)) {
    r.check_keys(*h, "shear.", {"local_damping", "restitution"});
    s.shear_damping = r.damping(*h, "shear.", s.shear_damping);
  }
  if (const toml::table* t = r.table(root, "time", false)) {
    r.check_keys(*t, "time.", {"safety", "dt", "threads"});
    s.dt_safety = r.number(*t, "time.", "safety", s.dt_safety, 0, 2, true);
    s.dt = r.number(*t, "time.", "dt", s.dt, 0, 1);
    s.threads = r.integer(*t, "time.", "threads", s.threads, 1, 256);
  }
  if (const toml::table* o = r.table(root, "output", false)) {
    r.check_keys(*o, "output.", {"every", "vtk", "vtk_every", "checkpoint_seconds", "sample_csv"});
    if (const toml::node* n = o->get("vtk")) {
      const auto v = n->value<bool>();
      if (!v || !n->is_boolean()) r.fail("output.vtk", "expected true or false");
      s.write_vtk = *v;
    }
    if (const toml::node* n = o->get("sample_csv")) {
      const auto v = n->value<bool>();
      if (!v || !n->is_boolean()) r.fail("output.sample_csv", "expected true or false");
      s.write_sample_csv = *v;
    }
    s.checkpoint_seconds = r.number(*o, "output.", "checkpoint_seconds", s.checkpoint_seconds, 0, 1e9, true);
    s.output_every = r.integer(*o, "output.", "every", s.output_every, 1, 1000000000);
    s.vtk_every = r.integer(*o, "output.", "vtk_every", s.vtk_every, 0, 1000000000);
    if (!s.write_vtk && s.vtk_every > 0) r.fail("output.vtk_every", "VTK frames asked for with output.vtk = false");
  }
  return s;
}

}  // namespace polydem
