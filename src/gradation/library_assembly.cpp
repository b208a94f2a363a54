// The library: the chosen mode's prefix of every class, with its classes,
// parameters and summary.
#include <tbb/parallel_for.h>

#include <algorithm>
#include <numbers>
#include <sstream>
#include <utility>

#include "candidates.hpp"
#include "polydem/geometry/descriptors.hpp"
#include "polydem/gradation/clump_fit.hpp"

namespace polydem::detail {

namespace {

ShapeDescriptors sphere_descriptors(double d) {
  constexpr double kPi = std::numbers::pi;
  ShapeDescriptors s;
  s.volume = kPi / 6 * d * d * d;
  s.surface_area = kPi * d * d;
  s.equivalent_diameter = d;
  s.box.long_dim = s.box.intermediate_dim = s.box.short_dim = d;
  s.sieve_size = d;
  s.sphericity = 1;
  s.zingg = ZinggClass::equant;
  return s;
}

/// Library particle w from candidate k (item i of class c); completes the
/// candidate's descriptors and fits the clump where the settings ask.
void fill_particle(LibraryParticle& p, std::size_t w, const ClassSequence& q, std::size_t c, std::size_t i,
                   Candidate& k, const GenerateSettings& s) {
  const SizeClass& b = q.bounds;
  p.id = static_cast<std::uint32_t>(w);
  p.size_class = static_cast<int>(c);
  p.seed = particle_seed(q, i);
  p.drawn_size = k.drawn;
  p.volume = k.volume;
  p.mass = s.density * k.volume;
  if (s.representation == Representation::sphere) {
    p.radius = k.drawn / 2;
    p.principal_moments = Vec3::Constant(0.4 * p.radius * p.radius * k.volume);
    p.descriptors = sphere_descriptors(k.drawn);
    return;
  }
  if (!k.has_descriptors) k.descriptors = describe(k.cut.shape, k.cut.props.volume);
  classify_needle_flaky(k.descriptors, 0.5 * (b.lower + b.upper));
  p.descriptors = k.descriptors;
  p.radius = k.cut.radius;
  p.centroid = k.cut.props.centroid;
  p.principal_moments = k.cut.props.principal_moments;
  p.principal_axes = k.cut.props.principal_axes;
  p.shape = k.cut.shape;
  p.planes = k.cut.planes;
  p.effective_cuts = k.cut.effective_cuts;
  p.uncut_volume = k.cut.uncut_volume;
  p.curved_volume = k.cut.curved_volume;
  p.ball_volume = k.cut.ball_volume;
  if (s.representation == Representation::clump) {
    const ClumpFit fit = fit_clump(p.shape, s.clump_spheres);
    p.clump = fit.spheres;
    p.clump_coverage = fit.coverage;
  }
}

std::vector<LibraryClass> library_classes(const GradationReport& rep) {
  const ModeOutcome& o = rep.modes[static_cast<int>(rep.chosen)];
  std::vector<LibraryClass> out;
  for (std::size_t c = 0; c < rep.classes.size(); ++c) {
    LibraryClass lc;
    lc.upper = rep.classes[c].upper;
    lc.lower = rep.classes[c].lower;
    lc.fraction = rep.classes[c].fraction;
    lc.target_mass = rep.target_mass[c];
    lc.count = o.count[c];
    lc.achieved_mass = o.mass[c];
    out.push_back(lc);
  }
  return out;
}

/// The library's mass re-binned by each particle's sieve size.
std::vector<double> mass_by_sieve(const std::vector<LibraryParticle>& particles, const std::vector<SizeClass>& classes) {
  std::vector<double> out(classes.size() + 1, 0.0);
  for (const LibraryParticle& p : particles) {
    const long c = find_class(classes, p.descriptors.sieve_size);
    out[static_cast<std::size_t>(std::max(c, 0L))] += p.mass;
  }
  return out;
}

LibraryParameters library_parameters(const GenerateSettings& s, const GradationReport& rep) {
  LibraryParameters pr;
  pr.generator = s.generator;
  pr.gradation_source = s.curve.source;
  pr.gradation_name = s.curve.name;
  for (const GradationPoint& g : s.curve.points) pr.curve_sizes.push_back(g.size), pr.curve_passing.push_back(g.passing);
  pr.min_size = s.gradation.min_size;
  pr.fines = s.gradation.treatment;
  pr.size_divisor = s.gradation.size_divisor;
  pr.fine_fraction = s.gradation.fine_fraction;
  pr.plane_count = s.particle.cuts.plane_count;
  pr.zeta_set = s.particle.cuts.zeta_set;
  pr.l_min = s.particle.cuts.l_min;
  pr.normals = s.particle.cuts.normals;
  pr.tessellation = s.particle.sphere.tessellation;
  pr.resolution = s.particle.sphere.resolution;
  pr.fit = s.particle.sphere.fit;
  pr.grid_bits = s.particle.grid_bits;
  pr.density = s.density;
  pr.seed = s.seed;
  pr.size_by = s.size_by;
  pr.correction = s.correction;
  pr.within_class = s.within_class;
  pr.clump_spheres = s.representation == Representation::clump ? s.clump_spheres : 0;
  pr.target_mass = s.amount.solid_mass;
  pr.solid_volume = s.amount.solid_volume;
  if (s.amount.box) pr.box = {s.amount.box->x(), s.amount.box->y(), s.amount.box->z()};
  pr.porosity = s.amount.porosity;
  pr.paper_factor = s.paper_factor;
  pr.paper_p = rep.paper.p;
  pr.sieve_rel_tol = kSieveRelTol;
  return pr;
}

std::string library_summary(const GenerateSettings& s, const GradationReport& rep) {
  std::ostringstream os;
  os.precision(4);
  const ModeOutcome& o = rep.modes[static_cast<int>(s.correction)];
  os << s.gradation.summary << " Amount: " << s.amount.summary << ". Correction '" << to_string(s.correction)
     << "', sizes by " << to_string(s.size_by) << ": " << o.total_count() << " particles, " << o.total_mass()
     << " kg for a target of " << rep.total_target << " kg (" << 100 * (o.total_mass() / rep.total_target - 1)
     << " %).";
  return os.str();
}

}  // namespace

ParticleLibrary assemble_library(ClassPlan& plan, const GenerateSettings& s, GradationReport& rep, Progress& progress) {
  const bool polyhedral = s.representation != Representation::sphere;
  const bool heavy = polyhedral && (s.size_by == SizeBy::sphere || s.representation == Representation::clump);
  const std::vector<std::size_t>& chosen = plan.of(s.correction);
  std::vector<std::pair<std::size_t, std::size_t>> members;
  for (std::size_t c = 0; c < plan.seq.size(); ++c)
    for (std::size_t i = 0; i < chosen[c]; ++i) members.emplace_back(c, i);
  progress.total = progress.done + (heavy ? members.size() : 0);

  ParticleLibrary lib;
  lib.representation = s.representation;
  lib.particles.resize(members.size());
  tbb::parallel_for(std::size_t{0}, members.size(), [&](std::size_t w) {
    const auto [c, i] = members[w];
    fill_particle(lib.particles[w], w, plan.seq[c], c, i, plan.seq[c].items[i], s);
    if (heavy) progress.tick();
  });
  lib.classes = library_classes(rep);
  rep.library_mass_by_sieve = mass_by_sieve(lib.particles, rep.classes);
  lib.parameters = library_parameters(s, rep);
  lib.summary = library_summary(s, rep);
  return lib;
}

}  // namespace polydem::detail
