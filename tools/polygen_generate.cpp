// polygen generate: a particle library that follows a sieve gradation.
#include <tbb/global_control.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "cli_common.hpp"
#include "polydem/gradation/generation_estimate.hpp"
#include "polydem/gradation/generator.hpp"
#include "polydem/io/atomic_file.hpp"
#include "polydem/io/gradation_report.hpp"
#include "polydem/io/library.hpp"
#include "polydem/io/progress.hpp"
#include "polydem/io/vtk_library.hpp"
#include "polygen_commands.hpp"

namespace polydem::polygen {
namespace {

struct Options {
  std::string gradation, output, vtk, report;
  bool no_vtk = false;
  double min_size_mm = 10;
  std::string fines = "scalp";
  double scale_from_mm = 0;
  std::optional<double> mass;
  std::string box;
  std::optional<double> porosity, void_ratio;
  double density = 2650;
  int planes = 3;
  std::string zeta = "0.3,0.4,0.5";
  std::optional<double> l_min;
  std::string normals = "eq4";
  std::string sphere = "icosphere";
  int resolution = 2;
  std::string fit = "inscribed";
  std::string size_by = "sieve";
  std::string correction = "exact";
  double paper_factor = 0.8;
  std::string within = "log-uniform";
  std::string representation = "polyhedron";
  std::string compare = "exact";
  int clump_spheres = 8;
  std::string seed = "1";
  int threads = 0;
  std::optional<double> max_memory_gb;
  bool allow_short_classes = false;
  bool quiet = false;
  bool force = false;
};


std::string fmt(double x) {
  std::ostringstream os;
  os << x;
  return os.str();
}

/// Physical memory [bytes] (0 if unknown).
double physical_memory() {
  const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGE_SIZE);
  return pages > 0 && page > 0 ? static_cast<double>(pages) * static_cast<double>(page) : 0.0;
}

/// Refuses settings whose estimated memory exceeds --max-memory (default: half
/// of the physical memory), before anything is drawn or built.
void check_memory(const GenerateSettings& s, const Options& o) {
  const double gb = 1e9, physical = physical_memory();
  if (o.max_memory_gb && !(*o.max_memory_gb > 0 && std::isfinite(*o.max_memory_gb)))
    throw cli::InputError("--max-memory " + fmt(*o.max_memory_gb) + ": expected a positive size in GB");
  const double limit = o.max_memory_gb ? *o.max_memory_gb * gb : 0.5 * physical;
  if (!(limit > 0)) return;
  const GenerationEstimate e = estimate_generation(s);
  if (e.bytes <= limit) return;
  std::ostringstream os;
  os.precision(3);
  os << (o.mass ? "--mass " + fmt(*o.mass) : "--box " + o.box) << ": about " << e.particles_built
     << " particles to build, an estimated " << e.bytes / gb << " GB of memory, more than the limit of " << limit / gb
     << " GB (";
  if (o.max_memory_gb) os << "--max-memory";
  else os << "half of the " << physical / gb << " GB of physical memory; --max-memory GB raises it";
  os << "): reduce the amount or the sphere resolution";
  throw cli::InputError(os.str());
}

/// x rounded up to 3 significant digits.
double round_up3(double x) {
  if (!(x > 0) || !std::isfinite(x)) return x;
  const double scale = std::pow(10.0, std::floor(std::log10(x)) - 2);
  return std::ceil(x / scale * (1 - 1e-12)) * scale;
}

/// Refuses an amount too small for some class to hold one particle (the
/// library would miss that class's share), naming the class, its share, the
/// mass of one particle and the smallest amount that holds one; with
/// --allow-short-classes, the same as a warning on stderr.
void check_classes_hold_a_particle(const GenerateSettings& s, const Options& o) {
  const std::vector<ClassShortfall> short_classes = classes_short_of_one_particle(s);
  if (short_classes.empty()) return;
  const ClassShortfall* worst = &short_classes.front();
  for (const ClassShortfall& f : short_classes)
    if (f.amount_factor > worst->amount_factor) worst = &f;
  const SizeClass& c = s.gradation.classes[worst->index];
  std::ostringstream os;
  os.precision(3);
  os << "class " << fmt(c.upper * 1e3) << "-" << fmt(c.lower * 1e3) << " mm: its share of "
     << (o.mass ? "--mass " + fmt(*o.mass) : "--box " + o.box) << " is " << worst->target_mass
     << " kg, less than one particle of the class (" << worst->particle_mass << " kg on average, "
     << worst->smallest_mass << " kg at " << fmt(c.lower * 1e3) << " mm, at " << fmt(s.density) << " kg/m^3)";
  if (short_classes.size() > 1) os << " (" << short_classes.size() - 1 << " more class(es) too)";
  os << ": the library would miss up to " << 100 * c.fraction << " % of its mass; ";
  if (o.mass) {
    os << "--mass " << round_up3(*o.mass * worst->amount_factor) << " or more holds one";
  } else {
    const Vec3 box = parse_box(o.box) * std::cbrt(worst->amount_factor);
    os << "--box " << round_up3(box.x()) << "x" << round_up3(box.y()) << "x" << round_up3(box.z())
       << " or larger holds one";
  }
  if (o.allow_short_classes) {
    std::fprintf(stderr, "polygen: WARNING: %s (accepted: --allow-short-classes)\n", os.str().c_str());
    return;
  }
  os << " (--allow-short-classes accepts the shortfall)";
  throw cli::InputError(os.str());
}

template <class F>
auto option(const std::string& name, const std::string& value, F&& f) {
  try {
    return f();
  } catch (const std::invalid_argument& e) {
    throw cli::InputError(name + " " + value + ": " + e.what());
  }
}

/// The seed as written: decimal digits only, at most 2^64 - 1 (a "-1" would
/// otherwise wrap to 2^64 - 1).
std::uint64_t parse_seed(const std::string& text) {
  const bool digits = !text.empty() && text.size() <= 20 &&
                      std::all_of(text.begin(), text.end(), [](char c) { return c >= '0' && c <= '9'; });
  errno = 0;
  const unsigned long long v = digits ? std::strtoull(text.c_str(), nullptr, 10) : 0;
  if (!digits || errno == ERANGE)
    throw cli::InputError("--seed " + text + ": expected a whole number in 0 .. 18446744073709551615");
  return v;
}

std::vector<double> parse_zeta(const std::string& text) {
  std::vector<double> out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    char* end = nullptr;
    const double z = std::strtod(item.c_str(), &end);
    if (item.empty() || *end != '\0') throw cli::InputError("--zeta '" + text + "': '" + item + "' is not a number");
    if (!(z > 0 && z <= 1)) throw cli::InputError("--zeta " + item + ": expected zeta in (0, 1]");
    out.push_back(z);
  }
  if (out.empty()) throw cli::InputError("--zeta '" + text + "': expected a comma-separated list such as 0.3,0.4,0.5");
  return out;
}

/// `path` with its extension replaced; a ".cbor" ending goes first, so that
/// "x.polylib.cbor" gives "x.vtp" like "x.polylib".
std::string replace_extension(const std::string& path, const std::string& ext) {
  std::filesystem::path p(path);
  if (library_encoding_for(path) == LibraryEncoding::cbor) p.replace_extension();
  return p.replace_extension(ext).string();
}

GenerateSettings settings_from(const Options& o) {
  GenerateSettings s;
  s.generator = "polygen 0.1.0";
  s.representation = option("--representation", o.representation, [&] { return parse_representation(o.representation); });
  s.size_by = option("--size-by", o.size_by, [&] { return parse_size_by(o.size_by); });
  s.correction = option("--correction", o.correction, [&] { return parse_correction(o.correction); });
  s.within_class = option("--within-class", o.within, [&] { return parse_within_class(o.within); });
  const FineTreatment fines = option("--fines", o.fines, [&] { return parse_fine_treatment(o.fines); });
  if (!(o.density > 0) || !std::isfinite(o.density))
    throw cli::InputError("--density " + fmt(o.density) + ": expected a positive density in kg/m^3");
  s.density = o.density;
  s.seed = parse_seed(o.seed);
  if (o.threads < 0 || o.threads > 4096)
    throw cli::InputError("--threads " + std::to_string(o.threads) + ": expected 0 (all cores) or a thread count in 1 .. 4096");
  if (!(o.paper_factor >= 0 && o.paper_factor <= 1))
    throw cli::InputError("--paper-factor " + fmt(o.paper_factor) + ": expected a value in [0, 1]");
  s.paper_factor = o.paper_factor;
  if (o.compare != "exact" && o.compare != "estimate")
    throw cli::InputError("--compare " + o.compare + ": expected exact or estimate");
  s.build_all_modes = o.compare == "exact";

  // Particle shape.
  ParticleSpec& p = s.particle;
  const bool polyhedral = s.representation != Representation::sphere;
  if (o.planes > 1000)
    throw cli::InputError("--planes " + std::to_string(o.planes) + ": expected at most 1000 cutting planes");
  if (o.planes < 0 || (polyhedral && o.planes == 0))
    throw cli::InputError("--planes " + std::to_string(o.planes) + ": expected at least 1 cutting plane for " +
                          o.representation + " particles");
  p.cuts.plane_count = o.planes;
  p.cuts.normals = option("--normals", o.normals, [&] { return parse_normal_scheme(o.normals); });
  if (o.l_min) {
    if (!(*o.l_min >= 0 && *o.l_min < 1)) throw cli::InputError("--l-min " + fmt(*o.l_min) + ": expected a value in [0, 1)");
    p.cuts.zeta_set.clear();
    p.cuts.l_min = *o.l_min;
  } else {
    p.cuts.zeta_set = parse_zeta(o.zeta);
  }
  p.sphere.tessellation = option("--sphere", o.sphere, [&] { return parse_tessellation(o.sphere); });
  p.sphere.fit = option("--sphere-fit", o.fit, [&] { return parse_fit(o.fit); });
  if (p.sphere.tessellation == SphereTessellation::icosphere && (o.resolution < 0 || o.resolution > 5))
    throw cli::InputError("--sphere-resolution " + std::to_string(o.resolution) + ": expected an icosphere level in 0..5");
  if (p.sphere.tessellation == SphereTessellation::fibonacci && (o.resolution < 4 || o.resolution > 20000))
    throw cli::InputError("--sphere-resolution " + std::to_string(o.resolution) +
                          ": expected a fibonacci vertex count in 4..20000");
  p.sphere.resolution = o.resolution;
  if (s.representation == Representation::clump && (o.clump_spheres < 1 || o.clump_spheres > 1000))
    throw cli::InputError("--clump-spheres " + std::to_string(o.clump_spheres) + ": expected 1..1000 spheres");
  s.clump_spheres = o.clump_spheres;

  // Gradation.
  s.curve = read_gradation(o.gradation);
  if (!(o.min_size_mm > 0) || !std::isfinite(o.min_size_mm))
    throw cli::InputError("--min-size " + fmt(o.min_size_mm) + ": expected a positive size in mm");
  if (o.scale_from_mm != 0 && fines != FineTreatment::scale)
    throw cli::InputError("--scale-from " + fmt(o.scale_from_mm) + ": only meaningful with --fines scale");
  if (o.scale_from_mm < 0) throw cli::InputError("--scale-from " + fmt(o.scale_from_mm) + ": expected a positive size in mm");
  try {
    s.gradation = model_gradation(s.curve, o.min_size_mm * 1e-3, fines, o.scale_from_mm * 1e-3);
  } catch (const GradationError& e) {
    const std::string opt = fines == FineTreatment::scale ? "--min-size " + fmt(o.min_size_mm) + " --fines scale"
                                                          : "--min-size " + fmt(o.min_size_mm);
    throw cli::InputError(opt + ": " + o.gradation + ": " + e.what());
  }

  // Amount.
  const bool has_box = !o.box.empty();
  if (o.mass.has_value() == has_box)
    throw cli::InputError("the amount: expected exactly one of --mass KG or --box LxWxH (with --porosity or --void-ratio)");
  if (o.mass) {
    if (o.porosity || o.void_ratio) throw cli::InputError("--porosity/--void-ratio: only meaningful with --box");
    s.amount = option("--mass", fmt(*o.mass), [&] { return amount_from_mass(*o.mass, o.density); });
  } else {
    if (o.porosity.has_value() == o.void_ratio.has_value())
      throw cli::InputError("--box " + o.box + ": expected exactly one of --porosity or --void-ratio");
    const Vec3 box = option("--box", o.box, [&] { return parse_box(o.box); });
    double n = 0;
    if (o.porosity) {
      if (!(*o.porosity >= 0 && *o.porosity < 1))
        throw cli::InputError("--porosity " + fmt(*o.porosity) + ": expected a value in [0, 1)");
      n = *o.porosity;
    } else {
      n = option("--void-ratio", fmt(*o.void_ratio), [&] { return porosity_from_void_ratio(*o.void_ratio); });
    }
    s.amount = amount_from_box(box, n, o.density);
  }
  if (polyhedral) validate(s.particle.cuts);
  return s;
}

int run(const Options& o) {
  GenerateSettings s = settings_from(o);
  check_memory(s, o);
  check_classes_hold_a_particle(s, o);
  // Stage every output first: a bad directory fails before the work, and on any
  // error the destructors remove the temporary files.
  const std::string vtk_path = o.vtk.empty() ? replace_extension(o.output, ".vtp") : o.vtk;
  const std::string report_base = o.report.empty() ? replace_extension(o.output, "") + ".report" : o.report;
  std::vector<std::string> outputs = {o.output, report_base + ".csv", report_base + ".svg"};
  if (!o.no_vtk) outputs.push_back(vtk_path);
  std::error_code ec;
  for (const std::string& path : outputs)
    if (std::filesystem::exists(path, ec) && !o.force)
      throw cli::InputError(path + ": exists; expected a new file name (--force replaces it)");
  AtomicFileSet files;
  AtomicFile& library_file = files.add(o.output);
  AtomicFile& csv_file = files.add(report_base + ".csv");
  AtomicFile& svg_file = files.add(report_base + ".svg");
  AtomicFile* vtk_file = o.no_vtk ? nullptr : &files.add(vtk_path);

  std::optional<tbb::global_control> threads;
  if (o.threads > 0) threads.emplace(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(o.threads));
  ProgressBar bar("polygen generate", !o.quiet);
  s.progress = [&](std::size_t done, std::size_t total) { bar.update(done, total); };
  const GeneratedLibrary g = generate_library(s);
  bar.finish(std::to_string(g.report.particles_built) + " particles built, " +
             std::to_string(g.library.particles.size()) + " in the library");

  // Every file is written and synced before any replaces its target (the
  // set's commit): a full disk or a file size limit leaves all earlier
  // outputs as they were.
  write_library(g.library, library_file.stream(), library_encoding_for(o.output));
  library_file.close();  // a failed write is reported before the next file is written
  write_report_csv(g.report, csv_file.stream());
  csv_file.close();
  write_report_svg(g.report, svg_file.stream());
  svg_file.close();
  if (vtk_file) {
    // The VTK writer stages its own temporary file; it writes to ours.
    try {
      write_library_vtp(g.library, vtk_file->temp_path().string());
    } catch (const std::runtime_error& e) {  // it names our temporary file
      throw std::runtime_error("cannot write '" + vtk_path + "' (" + e.what() + ")");
    }
    vtk_file->close();
  }
  files.commit();

  std::printf("%s\n%s\n%s\n", s.gradation.summary.c_str(), ("amount: " + s.amount.summary).c_str(),
              ("library: " + g.library.summary).c_str());
  std::printf("%s", format_report(g.report).c_str());
  std::printf("wrote %s (%zu particles)%s, %s.csv, %s.svg\n", o.output.c_str(), g.library.particles.size(),
              vtk_file ? (", " + vtk_path).c_str() : "", report_base.c_str(), report_base.c_str());
  return 0;
}

}  // namespace

Command add_generate(CLI::App& app) {
  auto o = std::make_shared<Options>();
  CLI::App* sub = app.add_subcommand("generate", "build a particle library that follows a sieve gradation");
  sub->add_option("--gradation", o->gradation, "gradation curve: .csv (size_mm,passing_percent lines) or .toml (sizes_mm, passing_percent arrays)")->required();
  sub->add_option("-o,--output", o->output, "library file to write: JSON, or CBOR for a name ending in .cbor (docs/library-format.md)")->required();
  sub->add_option("--vtk", o->vtk, "ParaView file (.vtp) of the library on a grid [default: OUTPUT with .vtp]");
  sub->add_flag("--no-vtk", o->no_vtk, "do not write the .vtp file");
  sub->add_option("--report", o->report, "gradation report path prefix: writes PREFIX.csv and PREFIX.svg [default: OUTPUT without extension + .report]");
  sub->add_option("--min-size", o->min_size_mm, "smallest modelled size d_min [mm]")->capture_default_str();
  sub->add_option("--fines", o->fines, "mass finer than d_min: scalp (drop, renormalise), substitute (equal-quantity replacement in proportion to the modelled classes' masses), scale (similar gradation: all sizes / (scale-from / d_min))")->capture_default_str();
  sub->add_option("--scale-from", o->scale_from_mm, "with --fines scale: curve size [mm] that maps to d_min [default: the finest sieve]");
  sub->add_option("--mass", o->mass, "target solid mass of the library [kg]");
  sub->add_option("--box", o->box, "box L x W x H [m], e.g. 0.3x0.3x0.2: solid volume V_box (1 - n)");
  sub->add_option("--porosity", o->porosity, "porosity n in [0, 1) of the box");
  sub->add_option("--void-ratio", o->void_ratio, "void ratio e >= 0 of the box (V_s = V_box / (1 + e)); the paper: 0.35");
  sub->add_option("--density", o->density, "solid density [kg/m^3]")->capture_default_str();
  sub->add_option("--planes", o->planes, "cutting planes per particle")->capture_default_str();
  sub->add_option("--zeta", o->zeta, "cutting ratios zeta in (0, 1], drawn uniformly from this set")->capture_default_str();
  sub->add_option("--l-min", o->l_min, "draw zeta from Eq. 3, uniform in (l_min, 1], instead of --zeta");
  sub->add_option("--normals", o->normals, "plane normals: eq1, eq4 (paper) or uniform")->capture_default_str();
  sub->add_option("--sphere", o->sphere, "sphere tessellation: icosphere or fibonacci")->capture_default_str();
  sub->add_option("--sphere-resolution", o->resolution, "icosphere level (1: 42, 2: 162, 3: 642 vertices) or fibonacci vertex count")->capture_default_str();
  sub->add_option("--sphere-fit", o->fit, "sphere polyhedron vs the sphere: inscribed, circumscribed or equal-volume")->capture_default_str();
  sub->add_option("--size-by", o->size_by, "size the gradation refers to: sieve (sieve size of the cut particle) or sphere (diameter before cutting, the paper)")->capture_default_str();
  sub->add_option("--correction", o->correction, "gradation correction: none (count by uncut sphere volume), paper (Eq. 5-13, targets / (1 - P)), exact (exact volumes)")->capture_default_str();
  sub->add_option("--paper-factor", o->paper_factor, "Eq. 13 factor of the paper correction")->capture_default_str();
  sub->add_option("--within-class", o->within, "sizes inside a class: uniform, log-uniform (by count) or mass-log (mass uniform in log size)")->capture_default_str();
  sub->add_option("--representation", o->representation, "particles: polyhedron, sphere (uncut) or clump (polyhedron + multi-sphere clump)")->capture_default_str();
  sub->add_option("--compare", o->compare, "report of the modes not chosen: exact (build their particles too) or estimate (scale their unbuilt particles by the measured volume ratio; faster)")->capture_default_str();
  sub->add_option("--clump-spheres", o->clump_spheres, "spheres per clump (greedy largest inscribed)")->capture_default_str();
  sub->add_option("--seed", o->seed, "random seed (particle i of class c uses stream_seed(stream_seed(seed, c), i))")->capture_default_str();
  sub->add_option("--threads", o->threads, "worker threads (0: all cores); results do not depend on it")->capture_default_str();
  sub->add_option("--max-memory", o->max_memory_gb, "refuse a library whose estimated memory exceeds this [GB] [default: half of the physical memory]");
  sub->add_flag("--allow-short-classes", o->allow_short_classes, "accept (with a warning) an amount too small for some class to hold one particle");
  sub->add_flag("--force", o->force, "replace existing output files (the library, .vtp and report)");
  sub->add_flag("-q,--quiet", o->quiet, "no progress bar on stderr");
  return [o] { return run(*o); };
}

}  // namespace polydem::polygen
