#include "polydem/scenes/shear_study.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "polydem/dynamics/rotation.hpp"
#include "polydem/scenes/packing.hpp"

namespace polydem {

namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

/// Highest point of a body [m].
double body_top(const World& w, std::uint32_t i) {
  const Pose pose = w.pose(i);
  switch (w.shape_kind(i)) {
    case ShapeKind::sphere: return pose.position.z() + w.sphere_radius(i);
    case ShapeKind::clump: {
      double top = -INFINITY;
      for (const ClumpMember& m : w.clump_members(i))
        top = std::max(top, pose.to_world(w.scale(i) * m.centre).z() + w.scale(i) * m.radius);
      return top;
    }
    case ShapeKind::polyhedron: {
      double top = -INFINITY;
      const double s = w.scale(i);
      for (const Vec3& v : w.shape(w.shape_of(i)).vertices) top = std::max(top, pose.to_world(s * v).z());
      return top;
    }
  }
  return pose.position.z();
}

double sample_top(const World& w) {
  double top = 0;
  for (std::uint32_t i = 0; i < w.body_count(); ++i) top = std::max(top, body_top(w, i));
  return top;
}

/// Bounding radius of a library particle in the representation's geometry.
double particle_radius(const LibraryParticle& p, Representation rep) {
  if (rep == Representation::sphere) return p.radius;
  if (rep == Representation::clump) {
    double r = 0;
    for (const ClumpSphere& c : p.clump) r = std::max(r, c.centre.norm() + c.radius);
    return r;
  }
  return p.shape.bounding_radius;
}

/// Mass-median and largest sieve size of the library [m].
std::pair<double, double> size_figures(const ParticleLibrary& lib) {
  std::vector<std::pair<double, double>> sm;
  double total = 0, dmax = 0;
  for (const LibraryParticle& p : lib.particles) {
    const double d = p.descriptors.sieve_size > 0 ? p.descriptors.sieve_size : 2 * p.radius;
    sm.push_back({d, p.volume});
    total += p.volume;
    dmax = std::max(dmax, d);
  }
  std::sort(sm.begin(), sm.end());
  double acc = 0;
  for (const auto& [d, v] : sm) {
    acc += v;
    if (acc >= 0.5 * total) return {d, dmax};
  }
  return {dmax, dmax};
}

WorldSettings stage_settings(const ShearTestSpec& spec, const StageDamping& damping, double dt) {
  WorldSettings ws;
  ws.laws.law = spec.law;
  ws.laws.volume_calibration = spec.volume_calibration;
  ws.laws.material = spec.material;
  ws.laws.restitution = damping.restitution;
  ws.laws.local_damping = damping.local;
  ws.gravity = Vec3(0, 0, -spec.gravity);
  ws.safety = spec.dt_safety;
  ws.dt = dt;
  ws.threads = spec.threads;
  ws.manifold.hold_fraction = spec.hold_fraction;
  return ws;
}

/// The step for the current bodies: the scene's dt, or the estimate times safety.
double choose_dt(World& w, const ShearTestSpec& spec, std::string* limit = nullptr) {
  if (spec.dt > 0) {
    if (limit) *limit = "set by the scene (time.dt)";
    return spec.dt;
  }
  WorldSettings s = w.settings();
  s.dt = 0;
  w.set_settings(s);
  const TimeStepEstimate e = w.estimate_time_step();
  if (limit) *limit = e.limiting;
  return e.critical * spec.dt_safety;
}

void set_dt(World& w, double dt) {
  WorldSettings s = w.settings();
  s.dt = dt;
  w.set_settings(s);
}

/// Steps with a stage name on blow-up.
void advance(World& w, std::int64_t n, const char* stage) {
  try {
    w.step(n);
  } catch (const BlowUpError& e) {
    throw StageBlowUp(std::string("stage ") + stage + ": " + e.what());
  }
}

}  // namespace

double inertial_number(double rate, double height, double d50, double density, double sigma_pa) {
  return rate / height * d50 * std::sqrt(density / sigma_pa);
}

double shear_rate_for(const ShearTestSpec& spec, const PreparedSample& s, double height) {
  if (spec.shear_rate > 0) return spec.shear_rate;
  const double sigma = *std::min_element(spec.normal_stress_kpa.begin(), spec.normal_stress_kpa.end()) * 1e3;
  return spec.target_inertial_number * height / (s.d50 * std::sqrt(spec.material.density / sigma));
}

PreparedSample prepare_sample(const ShearTestSpec& spec, const ParticleLibrary& lib, const StageProgress& progress) {
  if (lib.particles.empty()) throw std::invalid_argument(spec.library_path + ": the library has no particles");
  const auto t0 = std::chrono::steady_clock::now();
  PreparedSample out;
  out.representation = lib.representation;
  out.particles = lib.particles.size();
  std::tie(out.d50, out.d_max) = size_figures(lib);
  const ShearBox& box = spec.box;

  // Stage 1: random placement at reduced size in a column over the footprint.
  std::vector<double> radii, volumes;
  for (const LibraryParticle& p : lib.particles) {
    radii.push_back(particle_radius(p, lib.representation));
    volumes.push_back(p.volume);
    out.solid_volume += p.volume;
  }
  const double column = box.height() * spec.placement_height_factor;
  Placement placement;
  try {
    placement = place_random(radii, volumes, Vec3::Zero(), Vec3(box.length, box.width, column), spec.initial_scale,
                             spec.placement_attempts, spec.seed);
  } catch (const PlacementError& e) {
    throw std::invalid_argument(spec.source + ": placement failed (raise packing.height_factor or lower "
                                "packing.initial_scale): " + std::string(e.what()));
  }
  out.placement_scale = placement.scale;
  out.placement_solid_fraction = placement.solid_fraction;

  World& w = out.world;
  w.set_settings(stage_settings(spec, spec.growth_damping, 0));
  // The upper sides reach far above the column: a particle thrown up during
  // growth must not leave the box over them (docs/stability.md).
  out.walls = add_shear_box(w, box, preparation_wall_top(box, column), spec.box_friction.walls, out.d_max,
                            spec.max_shear_displacement);
  const double rho = spec.material.density;
  for (const PlacedBody& b : placement.bodies) {
    const LibraryParticle& p = lib.particles[b.index];
    const Quat4 q = quaternion_from_matrix(b.pose.rotation);
    std::uint32_t i = 0;
    switch (lib.representation) {
      case Representation::sphere:
        i = w.add_sphere(p.radius, World::sphere_mass(p.radius, rho), b.pose.position);
        break;
      case Representation::clump: {
        std::vector<ClumpMember> members;
        for (const ClumpSphere& c : p.clump) members.push_back({c.centre, c.radius});
        const BodyMass m{rho * p.volume, rho * p.principal_moments};
        i = w.add_clump(members, m, b.pose.position, q);
        break;
      }
      case Representation::polyhedron: {
        const std::uint32_t shape = w.add_shape(p.shape);
        i = w.add_polyhedron(shape, w.polyhedron_mass(shape, rho), b.pose.position, q);
        break;
      }
    }
    w.set_scale(i, placement.scale);
  }

  // Stage 2: growth to full size, under gravity and a free surface, with the
  // interparticle friction lowered to growth.friction (PFC practice: the
  // grains slide into a dense packing while they grow); then settling with
  // the material's friction restored (a frictionless packing is floppy and
  // does not come to rest: on the quick scene its unbalanced force ratio was
  // still 1.3 after 4e5 steps).
  const auto set_friction = [&](double mu) {
    WorldSettings ws = w.settings();
    ws.laws.material.friction = mu;
    w.set_settings(ws);
  };
  out.growth_friction = std::min(spec.growth_friction.value_or(spec.material.friction), spec.material.friction);
  set_friction(out.growth_friction);
  const std::int64_t relax_cap = out.growth_friction < spec.material.friction ? spec.relax_steps : 0;
  const std::int64_t total = spec.growth_steps + relax_cap + spec.max_settle_steps;  // for the progress line
  const std::int64_t chunk = 100;
  for (std::int64_t k = 0; k < spec.growth_steps; k += chunk) {
    const double s = placement.scale + (1 - placement.scale) * std::min(1.0, double(k + chunk) / spec.growth_steps);
    for (std::uint32_t i = 0; i < w.body_count(); ++i) w.set_scale(i, s);
    if (k % (10 * chunk) == 0) set_dt(w, choose_dt(w, spec));
    advance(w, chunk, "growth");
    if (progress) progress("grow", k + chunk, total);
  }
  const std::int64_t settle_chunk = 500;
  // Kinetic energy below settle_kinetic_ratio x weight x d50.
  const auto still = [&] {
    double ke = 0, mgd = 0;
    for (std::uint32_t i = 0; i < w.body_count(); ++i) {
      ke += 0.5 * w.mass(i) * w.velocity(i).squaredNorm();
      mgd += w.mass(i) * spec.gravity * out.d50;
    }
    return ke < spec.settle_kinetic_ratio * mgd;
  };
  // Relaxation at the growth's friction: the grown grains slide into the
  // dense packing before the friction is restored (no unbalance criterion:
  // a frictionless packing is floppy and need not come to rest).
  std::int64_t relax = 0;
  if (relax_cap > 0) {
    set_dt(w, choose_dt(w, spec));
    while (relax < relax_cap) {
      advance(w, settle_chunk, "relax");
      relax += settle_chunk;
      if (progress) progress("grow", spec.growth_steps + relax, total);
      if (w.contact_count() > 0 && still()) break;
    }
  }
  set_friction(spec.material.friction);
  out.dt = choose_dt(w, spec, &out.dt_limit);
  set_dt(w, out.dt);
  std::int64_t settle = 0;
  while (settle < spec.max_settle_steps) {
    advance(w, settle_chunk, "settle");
    settle += settle_chunk;
    if (progress) progress("grow", spec.growth_steps + relax_cap + settle, total);
    // At rest: balanced forces among touching bodies, and (since a cloud in
    // free fall has no contacts and so no unbalance) no motion to speak of.
    if (w.contact_count() > 0 && w.unbalanced_force_ratio() < spec.settle_unbalanced_ratio && still()) break;
  }
  out.growth_steps = spec.growth_steps + relax + settle;
  out.growth_unbalanced_ratio = w.unbalanced_force_ratio();
  out.height = sample_top(w);
  out.void_ratio = box.length * box.width * out.height / out.solid_volume - 1;
  out.growth_wall_s = seconds_since(t0);
  return out;
}

double nominal_area(const ShearBox& box) { return box.length * box.width; }

double void_ratio_of_box(const ShearBox& box, double solid_volume) {
  return box.length * box.width * box.height() / solid_volume - 1;
}

double corrected_area(const ShearBox& box, double d) {
  return box.width * std::max(box.length - std::abs(d), 1e-9 * box.length);
}

void set_box_stresses(ShearRecord& rec, const ShearBox& box, double d, double shear_force, double plate_force,
                      double offset0) {
  rec.shear_displacement = d;
  rec.shear_force = shear_force;
  rec.plate_force = plate_force;
  const double a = nominal_area(box), ac = corrected_area(box, offset0 + d);
  rec.shear_stress_kpa = shear_force / a * 1e-3;
  rec.plate_stress_kpa = plate_force / a * 1e-3;
  rec.shear_stress_corrected_kpa = shear_force / ac * 1e-3;
  rec.plate_stress_corrected_kpa = plate_force / ac * 1e-3;
}

CurveFigures read_curve(const std::vector<double>& d, const std::vector<double>& tau,
                        const std::vector<double>& sigma, double window, double residual_fraction) {
  CurveFigures f;
  const std::size_t n = std::min({d.size(), tau.size(), sigma.size()});
  if (n == 0) return f;
  auto mean = [&](const std::vector<double>& x, std::size_t i0, std::size_t i1) {
    double s = 0;
    for (std::size_t i = i0; i < i1; ++i) s += x[i];
    return s / double(i1 - i0);
  };
  // Every window [d_i, d_i + window] that ends inside the curve; its rows are
  // those with d in it. Rounding of d: a row within 1e-9 window of an end counts.
  const double eps = 1e-9 * window, end = d[n - 1];
  double best = -INFINITY;
  std::size_t j = 0;
  for (std::size_t i = 0; i < n && d[i] + window <= end + eps; ++i) {
    j = std::max(j, i + 1);
    while (j < n && d[j] <= d[i] + window + eps) ++j;
    const double m = mean(tau, i, j);
    if (m > best) best = m, f.peak_first = i, f.peak_last = j;
  }
  if (!std::isfinite(best)) f.peak_first = 0, f.peak_last = n;  // shorter than one window: the whole curve
  f.peak_shear_stress_kpa = mean(tau, f.peak_first, f.peak_last);
  f.peak_shear_displacement_m = mean(d, f.peak_first, f.peak_last);
  f.normal_stress_at_peak_kpa = mean(sigma, f.peak_first, f.peak_last);
  const double from = d[0] + (1 - residual_fraction) * (end - d[0]);
  std::size_t r0 = n - 1;
  while (r0 > 0 && d[r0 - 1] >= from - eps) --r0;
  f.residual_shear_stress_kpa = mean(tau, r0, n);
  f.residual_normal_stress_kpa = mean(sigma, r0, n);
  return f;
}

namespace {

constexpr std::int64_t kServoChunk = 10;
constexpr std::int64_t kJudgeEvery = 200;  ///< loading steps between judgements of its criteria
/// The lower half's x servo while loading acts on the mean horizontal force
/// of the last kHorizontalMean updates (one update's force from a few
/// contacts is noise), with kHorizontalGain x the plate's gain and at most
/// kHorizontalSpeed x the shear rate, and keeps the lower half at most
/// kBehind d50 behind the upper one (u >= -kBehind d50): the x sides'
/// extensions are built for u >= 0 (add_shear_box), and behind, the upper
/// x = 0 side's stands |u| inside the lower half. Moving the extensions to the
/// other sides as u changes sign was tried: each switch put a wall into or
/// took one from the bodies against the sides at once, and the loading never
/// came to rest.
constexpr std::size_t kHorizontalMean = 10;
constexpr double kHorizontalGain = 0.5, kHorizontalSpeed = 0.5;
constexpr double kBehind = 0.01;

/// The plate's servo (PFC): v = G (sigma - target), G = alpha A / (k dt n),
/// with sigma the plate force over the nominal area A = L W (the main fit's
/// convention) and k the plate contacts' stiffness measured from their state,
/// the sum over the plate's contact records of normal force / depth (at
/// least kn), for a velocity held over n steps (PFC's G is for n = 1: one
/// update per step; holding it n steps multiplies the loop gain by n, and
/// above 2 the plate oscillates). Not kn x the contact records: the manifold
/// law gives a body up to four records on a flat plate that share its force
/// (a level face: 1.41 kn in all), which divided the gain by up to four and
/// left loading unconverged. |v| is capped so the plate moves at most
/// 2e-4 d50 per step.
struct Servo {
  double area = 0, target = 0, alpha = 0.5, kn = 0, dt = 0, v_max = 0;
  int plate = -1;
  int hold = 1;  ///< steps between updates
  double stiffness = 0;  ///< k [N/m]
  int plate_bodies = 0, plate_contacts = 0;

  double stress(const World& w) const { return w.wall(plate).force.z() / area; }
  void measure(const World& w, std::vector<ContactRecord>& scratch) {
    w.contacts(scratch);
    std::vector<std::uint32_t> bodies;
    double k = 0;
    for (const ContactRecord& c : scratch)
      if (c.wall && c.body_b == static_cast<std::uint32_t>(plate)) {
        bodies.push_back(c.body_a);
        if (c.depth > 0) k += c.normal_force.norm() / c.depth;
      }
    plate_contacts = static_cast<int>(bodies.size());
    std::sort(bodies.begin(), bodies.end());
    plate_bodies = static_cast<int>(std::unique(bodies.begin(), bodies.end()) - bodies.begin());
    stiffness = std::max(k, kn);
  }
  double gain() const { return alpha * area / (stiffness * dt * hold); }
  void apply(World& w) const {
    const double v = std::clamp(gain() * (stress(w) - target), -v_max, v_max);
    w.set_wall_velocity(plate, Vec3(0, 0, v));
  }
};

/// Force [N] that the lower half (bodies below the plane, floor and lower
/// walls) exerts on the bodies above it (`upper`), plus what bodies of the
/// lower half exert directly on the upper box (a pebble straddling the plane
/// presses on an upper side), from the contact records of the last step. By
/// the upper half's balance this equals the load on the upper box and plate
/// up to the upper half's inertia: the shear force measured at the plane
/// rather than at the box's walls.
Vec3 force_across_plane(const World& w, const ShearBoxWalls& walls, const std::vector<std::uint8_t>& upper,
                                std::vector<ContactRecord>& scratch) {
  w.contacts(scratch);
  auto lower_wall = [&](std::uint32_t i) {
    return i == walls.floor || std::find(walls.lower.begin(), walls.lower.end(), i) != walls.lower.end();
  };
  Vec3 fx = Vec3::Zero();
  for (const ContactRecord& c : scratch) {
    const Vec3 on_b = c.normal_force + c.tangential_force;
    if (c.wall) {
      if (upper[c.body_a] && lower_wall(c.body_b)) fx -= on_b;  // the wall pushes the body by minus its force
      // A body of the lower half pushing the upper box (a side or the plate)
      // loads the upper box as the upper bodies do: the box measures it too.
      else if (!upper[c.body_a] && !lower_wall(c.body_b)) fx += on_b;
    } else if (upper[c.body_b] && !upper[c.body_a]) {
      fx += on_b;
    } else if (upper[c.body_a] && !upper[c.body_b]) {
      fx -= on_b;
    }
  }
  return fx;
}

}  // namespace

StressRun start_normal_stress(const ShearTestSpec& spec, const PreparedSample& sample, double sigma_kpa) {
  StressRun run;
  run.world = sample.world;
  run.walls = sample.walls;
  run.result.normal_stress_kpa = sigma_kpa;
  run.world.set_settings(stage_settings(spec, spec.loading_damping, sample.dt));
  add_plate(run.world, run.walls, spec.box, sample.height + 1e-3 * sample.d50, spec.box_friction.plate);
  return run;
}

namespace {

Servo make_servo(const ShearTestSpec& spec, const PreparedSample& sample, const StressRun& run) {
  Servo servo{nominal_area(spec.box),
              run.result.normal_stress_kpa * 1e3,
              spec.servo_alpha,
              spec.material.kn,
              sample.dt,
              2e-4 * sample.d50 / sample.dt,
              run.walls.plate,
              static_cast<int>(kServoChunk)};
  servo.stiffness = run.plate_stiffness > 0 ? run.plate_stiffness : spec.material.kn;
  return servo;
}

/// The one servo step of loading and shearing: the plate contacts' stiffness
/// measured (every update: a count kept for 200 steps, as before, let a plate
/// that met a whole layer of bodies at once move with the gain of one, and
/// bounce), the plate's velocity set, kServoChunk steps taken. While loading, the lower half is servo-controlled along x too, to
/// zero the horizontal force on the upper box (a laboratory box's halves are
/// not held against each other before shearing): v = -G F_x / A, G half the
/// plate's gain (the sample's shear stiffness is below the plate contacts'
/// normal one, so the loop is more stable than the plate's).
void servo_step(const ShearTestSpec& spec, const PreparedSample& sample, Servo& servo, StressRun& run,
                std::vector<ContactRecord>& scratch, const char* stage, bool loading) {
  World& w = run.world;
  servo.measure(w, scratch);
  run.plate_stiffness = servo.stiffness;
  servo.apply(w);
  if (loading && !run.recent.empty()) {
    const std::size_t n = std::min<std::size_t>(kHorizontalMean, run.recent.size());
    double fx = 0;
    for (std::size_t i = run.recent.size() - n; i < run.recent.size(); ++i) fx += run.recent[i].shear_force / n;
    const double rate = kHorizontalSpeed * shear_rate_for(spec, sample, w.wall(run.walls.plate).centre.z());
    const double g = kHorizontalGain * servo.gain() / servo.area;
    double v = std::clamp(-g * fx, -rate, rate);
    // Behind (u < 0) the x sides' extensions stand |u| inside the other half
    // (add_shear_box builds them for the shear direction): at most kBehind d50.
    if (box_offset(w, run.walls, spec.box) + v * servo.hold * servo.dt < -kBehind * sample.d50) v = std::max(v, 0.0);
    set_lower_box_velocity(w, run.walls, Vec3(v, 0, 0));
  }
  advance(w, kServoChunk, stage);
}

/// The loading criteria over the current window (StressRun::recent).
LoadingReport judge_loading(const ShearTestSpec& spec, const PreparedSample& sample, const StressRun& run,
                            const Servo& servo) {
  LoadingReport rep;
  rep.steps = run.loading_step;
  rep.plate_bodies = servo.plate_bodies;
  rep.plate_contacts = servo.plate_contacts;
  rep.plate_stiffness = servo.stiffness;
  const std::vector<StressRun::LoadSample>& win = run.recent;
  if (win.empty()) return rep;
  const double n = win.size(), a = nominal_area(spec.box);
  double fz = 0, fx = 0, worst = 0;
  for (const StressRun::LoadSample& x : win) {
    fz += x.plate_force / n, fx += x.shear_force / n;
    worst = std::max(worst, std::abs(x.plate_force / a - servo.target));
  }
  rep.window_s = (win.size() - 1) * kServoChunk * sample.dt;
  rep.plate_stress_kpa = fz / a * 1e-3;
  rep.shear_stress_kpa = fx / a * 1e-3;
  rep.stress_error = std::abs(fz / a - servo.target) / servo.target;
  rep.worst_stress_error = worst / servo.target;
  const double rate = shear_rate_for(spec, sample, win.back().plate_z);
  rep.plate_speed_ratio =
      rep.window_s > 0 ? std::abs(win.back().plate_z - win.front().plate_z) / rep.window_s / rate : INFINITY;
  rep.horizontal_force_ratio = fz > 0 ? std::abs(fx) / fz : INFINITY;
  const std::size_t window = static_cast<std::size_t>(std::max<std::int64_t>(2, spec.servo_hold_steps / kServoChunk));
  rep.converged = win.size() >= window && rep.stress_error < spec.servo_tolerance &&
                  rep.worst_stress_error < 5 * spec.servo_tolerance &&
                  rep.plate_speed_ratio < spec.loading_velocity_fraction &&
                  rep.horizontal_force_ratio < spec.loading_horizontal_fraction;
  return rep;
}

/// From loading to shearing: the upper box follows the loaded sample, the
/// lower half starts to move, the energy sums restart.
void begin_shear(const ShearTestSpec& spec, const PreparedSample& sample, StressRun& run) {
  const ShearBox& box = spec.box;
  World& w = run.world;
  StressResult& r = run.result;
  run.plate_z0 = w.wall(run.walls.plate).centre.z();
  run.offset0 = box_offset(w, run.walls, box);
  r.loading.pre_shear_offset_m = run.offset0;
  r.height_after_loading = run.plate_z0;
  r.void_ratio_after_loading = nominal_area(box) * run.plate_z0 / sample.solid_volume - 1;
  const double top = run.plate_z0 + std::max(sample.d_max, 0.25 * (run.plate_z0 - box.lower_height));
  try {
    set_upper_wall_top(w, run.walls, box, top);
  } catch (const std::runtime_error& e) {
    throw StageBlowUp(std::string("stage shear: ") + e.what());
  }
  r.upper_box_height = top - box.lower_height - box.gap;
  w.set_settings(stage_settings(spec, spec.shear_damping, sample.dt));
  r.shear_rate = shear_rate_for(spec, sample, run.plate_z0);
  r.inertial_number =
      inertial_number(r.shear_rate, run.plate_z0, sample.d50, spec.material.density, r.normal_stress_kpa * 1e3);
  set_lower_box_velocity(w, run.walls, Vec3(r.shear_rate, 0, 0));
  w.reset_energy();
  const double raw = spec.max_shear_displacement / (r.shear_rate * sample.dt);
  run.shear_steps = (static_cast<std::int64_t>(std::ceil(raw)) + kServoChunk - 1) / kServoChunk * kServoChunk;
  run.stage = StressRun::Stage::shear;
}

std::string loading_failure(const ShearTestSpec& spec, const LoadingReport& rep) {
  std::ostringstream os;
  os << "stage loading: the criteria were not met within loading.max_steps = " << spec.max_loading_steps
     << " steps: plate stress " << rep.plate_stress_kpa << " kPa (error " << rep.stress_error << ", worst "
     << rep.worst_stress_error << "; loading.tolerance " << spec.servo_tolerance << "), plate speed / shear rate "
     << rep.plate_speed_ratio << " (loading.velocity_fraction " << spec.loading_velocity_fraction
     << "), horizontal / plate force " << rep.horizontal_force_ratio << " (loading.horizontal_fraction "
     << spec.loading_horizontal_fraction << ")";
  return os.str();
}

}  // namespace

bool continue_normal_stress(const ShearTestSpec& spec, const PreparedSample& sample, StressRun& run,
                            const StageProgress& progress, const std::function<bool()>& pause,
                            const std::function<void(const StressRun&, std::int64_t)>& frame) {
  const auto t0 = std::chrono::steady_clock::now();
  struct Clock {  // adds this call's wall time to the run on every exit
    StressRun& run;
    std::chrono::steady_clock::time_point t0;
    ~Clock() { run.elapsed_s += seconds_since(t0); }
  } clock{run, t0};
  const ShearBox& box = spec.box;
  World& w = run.world;
  StressResult& r = run.result;
  Servo servo = make_servo(spec, sample, run);
  std::vector<ContactRecord> scratch;

  // Stage 3: loading, until every criterion holds over the last window of
  // hold_steps (judge_loading); the step cap is a failure of this stress.
  const std::size_t window = static_cast<std::size_t>(std::max<std::int64_t>(2, spec.servo_hold_steps / kServoChunk));
  while (run.stage == StressRun::Stage::load) {
    if (run.loaded || run.loading_step >= spec.max_loading_steps) {
      Servo probe = servo;  // the count at the end, for the report (the servo's own count is part of the state)
      probe.measure(w, scratch);
      r.loading = judge_loading(spec, sample, run, probe);
      r.loading_steps = run.loading_step;
      r.loading_converged = run.loaded;
      if (!run.loaded) {
        r.loading.pre_shear_offset_m = box_offset(w, run.walls, box);
        r.failure = loading_failure(spec, r.loading);
        run.plate_z0 = w.wall(run.walls.plate).centre.z();
        r.height_after_loading = run.plate_z0;
        r.void_ratio_after_loading = nominal_area(box) * run.plate_z0 / sample.solid_volume - 1;
        run.stage = StressRun::Stage::done;
        break;
      }
      begin_shear(spec, sample, run);
      if (frame && spec.vtk_every > 0) frame(run, 0);
      break;
    }
    if (pause && pause()) return false;
    servo_step(spec, sample, servo, run, scratch, "loading", true);
    run.loading_step += kServoChunk;
    const BoxForces now = box_forces(w, run.walls);
    run.recent.push_back({now.plate.z(), now.upper.x() + now.plate.x(), w.wall(run.walls.plate).centre.z()});
    if (run.recent.size() > window) run.recent.erase(run.recent.begin());
    if (run.recent.size() == window && run.loading_step % kJudgeEvery == 0)
      run.loaded = judge_loading(spec, sample, run, servo).converged;
    if (progress && run.loading_step % 1000 == 0) progress("load", run.loading_step, spec.max_loading_steps);
  }

  // Stage 4: shearing. Box forces are averaged over the output interval
  // (sampled at every servo update): the force on a wall from a few contacts
  // is noisy.
  const double z_plane = box.lower_height + 0.5 * box.gap;
  const double area = nominal_area(box);
  const std::int64_t every = std::max<std::int64_t>(kServoChunk, spec.output_every / kServoChunk * kServoChunk);
  std::vector<std::uint8_t> upper(w.body_count());
  while (run.stage == StressRun::Stage::shear) {
    if (run.shear_step >= run.shear_steps) {
      run.stage = StressRun::Stage::done;
      break;
    }
    if (pause && pause()) return false;
    servo_step(spec, sample, servo, run, scratch, "shear", false);
    run.shear_step += kServoChunk;
    if (frame && spec.vtk_every > 0 && run.shear_step % spec.vtk_every < kServoChunk)
      frame(run, run.shear_step / spec.vtk_every);
    const BoxForces now = box_forces(w, run.walls);
    run.interval.upper += now.upper, run.interval.plate += now.plate, run.interval.lower += now.lower;
    ++run.interval_samples;
    if (run.shear_step % every != 0 && run.shear_step < run.shear_steps) continue;
    ShearRecord rec;
    rec.time = run.shear_step * sample.dt;
    const double n = run.interval_samples;
    const BoxForces f{run.interval.lower / n, run.interval.upper / n, run.interval.plate / n};
    run.interval = BoxForces{}, run.interval_samples = 0;
    set_box_stresses(rec, box, r.shear_rate * rec.time, f.upper.x() + f.plate.x(), f.plate.z(), run.offset0);
    double upper_weight = 0;
    for (std::uint32_t i = 0; i < w.body_count(); ++i) {
      upper[i] = w.position(i).z() > z_plane;
      if (upper[i]) upper_weight += w.mass(i) * spec.gravity;
    }
    rec.wall_vertical_force = f.upper.z();
    rec.plane_normal_stress_kpa = (f.plate.z() + f.upper.z() + upper_weight) / area * 1e-3;
    rec.box_shear_stress_now_kpa = (now.upper.x() + now.plate.x()) / area * 1e-3;
    const Vec3 across = force_across_plane(w, run.walls, upper, scratch);
    rec.plane_shear_stress_now_kpa = across.x() / area * 1e-3;
    rec.plane_normal_stress_now_kpa = across.z() / area * 1e-3;
    rec.balance_normal_stress_now_kpa = (now.plate.z() + now.upper.z() + upper_weight) / area * 1e-3;
    rec.vertical_displacement = w.wall(run.walls.plate).centre.z() - run.plate_z0;
    rec.coordination = w.coordination_number();
    rec.unbalanced_ratio = w.unbalanced_force_ratio();
    rec.energy = w.energy();
    run.max_work = std::max({run.max_work, std::abs(rec.energy.work_walls), rec.energy.dissipated()});
    r.series.push_back(rec);
    if (progress) progress("shear", run.shear_step, run.shear_steps);
  }
  return true;
}

void read_stress_curves(StressResult& r, const ShearTestSpec& spec) {
  std::vector<double> d, tau, sigma, tau_c, sigma_c;
  r.max_dilation_m = r.max_contraction_m = r.dilation_after_contraction_m = 0;
  double lowest = 0;
  for (const ShearRecord& rec : r.series) {
    d.push_back(rec.shear_displacement);
    tau.push_back(rec.shear_stress_kpa), sigma.push_back(rec.plate_stress_kpa);
    tau_c.push_back(rec.shear_stress_corrected_kpa), sigma_c.push_back(rec.plate_stress_corrected_kpa);
    r.max_dilation_m = std::max(r.max_dilation_m, rec.vertical_displacement);
    lowest = std::min(lowest, rec.vertical_displacement);
    r.max_contraction_m = std::max(r.max_contraction_m, -lowest);
    r.dilation_after_contraction_m = std::max(r.dilation_after_contraction_m, rec.vertical_displacement - lowest);
  }
  r.nominal = read_curve(d, tau, sigma, spec.peak_window, spec.residual_fraction);
  r.corrected = read_curve(d, tau_c, sigma_c, spec.peak_window, spec.residual_fraction);
  r.plane_normal_stress_at_peak_kpa = r.wall_vertical_force_at_peak = 0;
  const std::size_t i0 = r.nominal.peak_first, i1 = r.nominal.peak_last;
  for (std::size_t i = i0; i < i1; ++i) {
    r.plane_normal_stress_at_peak_kpa += r.series[i].plane_normal_stress_kpa / double(i1 - i0);
    r.wall_vertical_force_at_peak += r.series[i].wall_vertical_force / double(i1 - i0);
  }
}

StressResult finish_normal_stress(const PreparedSample& sample, StressRun& run, const ShearTestSpec& spec) {
  StressResult r = std::move(run.result);
  r.steps = r.loading_steps + run.shear_steps;
  r.wall_s = run.elapsed_s;
  r.particle_steps_per_s = run.elapsed_s > 0 ? double(r.steps) * sample.particles / run.elapsed_s : 0;
  read_stress_curves(r, spec);
  if (!r.series.empty() && run.max_work > 0) r.energy_balance_error = std::abs(r.series.back().energy.balance) / run.max_work;
  return r;
}

StressResult run_normal_stress(const ShearTestSpec& spec, const PreparedSample& sample, double sigma_kpa,
                               const StageProgress& progress) {
  StressRun run = start_normal_stress(spec, sample, sigma_kpa);
  continue_normal_stress(spec, sample, run, progress, {});
  return finish_normal_stress(sample, run, spec);
}

}  // namespace polydem
