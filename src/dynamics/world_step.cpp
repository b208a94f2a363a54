// World::step: Verlet list, force evaluation (parallel, deterministic
// reduction), velocity Verlet translation and NO_SQUISH rotation.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>
#include <string>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "world_impl.hpp"

namespace polydem {
namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

bool moves(BodyKind k) { return k == BodyKind::free || k == BodyKind::force_driven; }

/// Merges the old slots into the new sorted pair list in place: a pair
/// present in both keeps its cache, points and springs, and its hold when
/// `holds` is aligned with the slots (it is then aligned with the new ones).
/// The survivors are first packed to the front in order, then spread to
/// their places from the back while the new pairs fill the gaps (a new pair
/// at k leaves more keys than survivors, so k is past every survivor not yet
/// moved). No fresh vector per rebuild: at 100,000 spheres writing the list
/// into new pages at every rebuild (page faults, then the copy) was a quarter
/// of a step.
void merge_slots(std::vector<PairSlot>& slots, std::vector<PersistentManifold>& holds,
                 const std::vector<BodyPair>& keys) {
  const bool holding = !holds.empty() && holds.size() == slots.size();
  const auto key = [&slots](std::size_t j) { return BodyPair{slots[j].a, slots[j].b}; };
  std::size_t live = 0;
  for (std::size_t j = 0, i = 0; j < slots.size(); ++j) {
    const BodyPair k = key(j);
    while (i < keys.size() && keys[i] < k) ++i;
    if (i == keys.size() || !(keys[i] == k)) continue;
    if (live != j) {
      slots[live] = slots[j];
      if (holding) holds[live] = holds[j];
    }
    ++live;
  }
  // a quarter to spare where the list outgrows its memory (a doubling would
  // leave up to half of a large list's memory unused)
  if (keys.size() > slots.capacity()) slots.reserve(keys.size() + keys.size() / 4);
  slots.resize(keys.size());
  if (holding) holds.resize(keys.size());
  for (std::size_t k = keys.size(); k-- > 0;) {
    if (live > 0 && key(live - 1) == keys[k]) {
      --live;
      if (live != k) {
        slots[k] = slots[live];
        if (holding) holds[k] = holds[live];
      }
    } else {
      slots[k] = PairSlot{};
      slots[k].a = keys[k].first;
      slots[k].b = keys[k].second;
      if (holding) holds[k] = PersistentManifold{};
    }
  }
  if (!holding) holds.clear();
}

/// Keeps `holds` aligned with `slots` while holding is on, empty while off
/// (a slot without its hold is queried: nothing held is lost but time).
void align_holds(std::vector<PersistentManifold>& holds, std::size_t n, bool on) {
  if (!on) holds.clear();
  else if (holds.size() != n) holds.assign(n, PersistentManifold{});
}

/// Exact rotation of q by the world angular velocity w over h. Below an
/// angle of 1e-2 rad sin and cos of a/2 come from their series to (a/2)^6
/// (truncation < (a/2)^8 / 8! < 1e-21: exact to round-off).
[[gnu::always_inline]] inline void rotate_world(Quat4& q, const Vec3& w, double h) {
  const double a2 = w.squaredNorm() * h * h;
  if (!(a2 > 0)) return;
  Vec3 e;
  double c;
  if (a2 < 4e-8) {
    // (a/2)^2 = x < 1e-8: the next terms, x^2 / 24 and x^2 / 120, are below
    // 4.2e-18, under half an ulp of 1 (a quasi-static step turns a grain by
    // 1e-6 rad or less)
    const double x = 0.25 * a2;
    c = 1 - 0.5 * x;
    e = (0.5 * h * (1 - x * (1.0 / 6))) * w;
  } else if (a2 < 1e-4) {
    const double x = 0.25 * a2;  // (a/2)^2
    c = 1 - x * (0.5 - x * (1.0 / 24 - x * (1.0 / 720)));
    const double sinc = 1 - x * (1.0 / 6 - x * (1.0 / 120 - x * (1.0 / 5040)));  // sin(a/2) / (a/2)
    e = (0.5 * h * sinc) * w;
  } else {
    const double a = std::sqrt(a2);
    e = w * (std::sin(0.5 * a) / (a / h));
    c = std::cos(0.5 * a);
  }
  const Quat4 r{c * q[0] - e[0] * q[1] - e[1] * q[2] - e[2] * q[3], c * q[1] + e[0] * q[0] + e[1] * q[3] - e[2] * q[2],
                c * q[2] - e[0] * q[3] + e[1] * q[0] + e[2] * q[1], c * q[3] + e[0] * q[2] - e[1] * q[1] + e[2] * q[0]};
  // Renormalised: |r|^2 = 1 + delta with delta of the order of the rounding,
  // where one Newton step for 1 / sqrt, (3 - |r|^2) / 2, is exact to
  // 3 delta^2 / 8 (no root, no division); the root otherwise.
  const double n2 = r[0] * r[0] + r[1] * r[1] + r[2] * r[2] + r[3] * r[3];
  const double inv = std::abs(n2 - 1) < 1e-6 ? 1.5 - 0.5 * n2 : 1 / std::sqrt(n2);
  for (int i = 0; i < 4; ++i) q[i] = r[i] * inv;
}

template <class F>
void parallel_range(int threads, std::size_t n, std::size_t grain, F&& f) {
  if (threads <= 1 || n < 2 * grain) {
    f(std::size_t{0}, n, 0);
    return;
  }
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, grain), [&](const tbb::blocked_range<std::size_t>& r) {
    const int slot = std::max(0, tbb::this_task_arena::current_thread_index());
    f(r.begin(), r.end(), slot);
  });
}

}  // namespace

double World::Impl::skin() const {
  if (settings.skin > 0) return settings.skin;
  double rmin = std::numeric_limits<double>::infinity();
  for (double r : radius) rmin = std::min(rmin, r);
  return std::isfinite(rmin) ? 0.1 * rmin : 0.0;
}

bool World::Impl::list_expired() const {
  if (!list_valid) return true;
  // db = max over bodies of |dx| + growth: the roots only for bodies that
  // grew, the rest by their largest squared displacement (the root is
  // monotone, so the same db)
  double db = 0, dw = 0, d2 = 0;
  for (std::size_t b = 0; b < x.size(); ++b) {
    const double g = radius[b] - r_ref[b], dx2 = (x[b] - x_ref[b]).squaredNorm();
    if (g > 0)
      db = std::max(db, std::sqrt(dx2) + g);
    else
      d2 = std::max(d2, dx2);
  }
  db = std::max(db, std::sqrt(d2));
  for (std::size_t k = 0; k < walls.size(); ++k) dw = std::max(dw, (walls[k].centre - wall_ref[k]).norm());
  return 2 * db > skin_used || db + dw > skin_used;
}

/// From this many bodies the Verlet list is found by the Embree BVH
/// (WorldSettings::pair_search automatic): docs/broadphase.md has sort-and-sweep
/// at 0.52 ms against 1.76 ms at 1,000 bodies and 19 ms against 5.1 ms at 10,000.
namespace {
constexpr std::size_t kBvhBodies = 5000;
}  // namespace

void World::Impl::rebuild_list() {
  const auto t0 = Clock::now();
  skin_used = skin();
  const std::size_t n = x.size();
  std::vector<BodyPair> keys;
  if (n >= 2) {
    // The pair list depends only on the current bounds (a forced rebuild,
    // never a refit), so a copied World rebuilds the same list.
    const PairSearch ps = settings.pair_search;
    const BroadphaseMethod method =
        ps == PairSearch::bvh || (ps == PairSearch::automatic && n >= kBvhBodies) ? BroadphaseMethod::embree_bvh
                                                                                  : BroadphaseMethod::sort_and_sweep;
    const std::string config = "threads=" + std::to_string(std::max(1, settings.threads));
    if (!broadphase.bp || broadphase.bp->settings().skin != 0.5 * skin_used ||
        broadphase.bp->settings().method != method || broadphase.bp->settings().embree_config != config) {
      BroadphaseSettings bs;
      bs.method = method;
      bs.skin = 0.5 * skin_used;
      bs.embree_config = config;  // Embree's threads: the World's
      broadphase.bp = std::make_unique<Broadphase>(bs);
    }
    broadphase.bp->invalidate();
    broadphase.bp->update(BodyBounds::spheres(x, radius));
    for (const BodyPair& pr : broadphase.bp->pairs()) {
      const std::uint32_t a = pr.first, b = pr.second;
      if (!moves(kind[a]) && !moves(kind[b])) continue;
      const double reach = radius[a] + radius[b] + skin_used;
      if ((x[b] - x[a]).squaredNorm() <= reach * reach) keys.push_back(pr);
    }
  }
  pairs = keys;
  merge_slots(slots, slot_holds, keys);
  std::vector<BodyPair> wkeys;
  for (std::uint32_t k = 0; k < walls.size(); ++k) {
    const Wall& w = walls[k];
    for (std::uint32_t b = 0; b < n; ++b) {
      if (!moves(kind[b])) continue;
      const double h = w.normal.dot(x[b] - w.centre);
      if (h > radius[b] + skin_used) continue;
      if (w.shape == WallShape::rectangle) {
        // the box solid reaches `thickness` behind the face (compute_wall)
        const double t = w.thickness > 0 ? w.thickness : 4 * radius[b];
        if (h < -t - radius[b] - skin_used) continue;
        const Vec3 r = x[b] - w.centre;
        const double reach = radius[b] + skin_used;
        if (std::abs(r.dot(w.u)) > w.half_u + reach || std::abs(r.dot(w.v)) > w.half_v + reach) continue;
      }
      wkeys.push_back({k, b});
    }
  }
  merge_slots(wall_slots, wall_slot_holds, wkeys);
  x_ref = x;
  r_ref = radius;
  wall_ref.resize(walls.size());
  for (std::size_t k = 0; k < walls.size(); ++k) wall_ref[k] = walls[k].centre;
  list_valid = true;
  ++profile.list_rebuilds;
  profile.broadphase += seconds_since(t0);
}

void World::Impl::evaluate_forces() {
  const int threads = settings.threads;
  if (static_cast<int>(scratch.size()) < threads + 1) scratch.resize(threads + 1);
  auto t0 = Clock::now();
  const bool holding = settings.manifold.hold_fraction > 0;
  align_holds(slot_holds, slots.size(), holding);
  align_holds(wall_slot_holds, wall_slots.size(), holding);
  PersistentManifold* const ph = holding ? slot_holds.data() : nullptr;
  PersistentManifold* const wh = holding ? wall_slot_holds.data() : nullptr;
  for (auto& sc : scratch) prepare_query(*sc.p);
  update_wall_solids();
  // Deterministic reduction: a fixed order (every pair slot, then every wall
  // slot), whatever the thread count. On one thread each slot is added as
  // soon as it is computed (one pass over the slots instead of two: the same
  // sums in the same order, so the same bits as the separate pass that
  // several threads need).
  const std::size_t n = x.size();
  for (std::size_t b = 0; b < n; ++b) contact_force[b] = Vec3::Zero(), torque[b] = Vec3::Zero();
  for (Wall& wl : walls) wl.force = wl.torque = Vec3::Zero();
  double dn = 0;
  // The overlap limit is checked here, in the pass over the active slots,
  // and reported by check_limits() at the end of the step.
  const double olim = settings.limits.max_overlap_fraction;
  overlap_violation = -1;
  const auto add_pair = [&](std::size_t k) {
    const PairSlot& s = slots[k];
    if (s.count == 0) return;
    if (overlap_violation < 0 && s.depth > olim * std::min(radius[s.a], radius[s.b]))
      overlap_violation = static_cast<std::int64_t>(k);
    contact_force[s.a] -= s.force_b;
    contact_force[s.b] += s.force_b;
    torque[s.a] += s.torque_a;
    torque[s.b] += s.torque_b;
    energy.friction_dissipated += s.friction_loss;
    dn += s.viscous_loss;
    if (s.queried) ++profile.pair_queries, profile.cache_hits += s.from_cache;
    profile.held += s.from_hold;
  };
  // wall totals accumulate in place (no per-step buffers)
  const auto add_wall = [&](std::size_t k) {
    const PairSlot& s = wall_slots[k];
    if (s.count == 0) return;
    profile.held += s.from_hold;
    if (overlap_violation < 0 && s.depth > olim * radius[s.b])
      overlap_violation = static_cast<std::int64_t>(slots.size() + k);
    contact_force[s.b] += s.force_b;
    torque[s.b] += s.torque_b;
    Wall& wl = walls[s.a];
    wl.force -= s.force_b;
    for (int i = 0; i < s.count; ++i)
      wl.torque -= (s.result[i].position - wl.centre).cross(s.result[i].fn + s.result[i].ft);
    wl.torque -= s.couple;
    energy.friction_dissipated += s.friction_loss;
    dn += s.viscous_loss;
  };
  if (threads <= 1) {
    ThreadScratch& sc = *scratch[0].p;
    for (std::size_t i = 0; i < slots.size(); ++i) compute_pair(slots[i], ph ? ph + i : nullptr, sc), add_pair(i);
    for (std::size_t i = 0; i < wall_slots.size(); ++i)
      compute_wall(wall_slots[i], wh ? wh + i : nullptr, sc), add_wall(i);
    profile.narrowphase += seconds_since(t0);
    t0 = Clock::now();
  } else {
    parallel_range(threads, slots.size(), 64, [&](std::size_t lo, std::size_t hi, int ts) {
      ThreadScratch& sc = *scratch[ts].p;
      for (std::size_t i = lo; i < hi; ++i) compute_pair(slots[i], ph ? ph + i : nullptr, sc);
    });
    parallel_range(threads, wall_slots.size(), 64, [&](std::size_t lo, std::size_t hi, int ts) {
      ThreadScratch& sc = *scratch[ts].p;
      for (std::size_t i = lo; i < hi; ++i) compute_wall(wall_slots[i], wh ? wh + i : nullptr, sc);
    });
    profile.narrowphase += seconds_since(t0);
    t0 = Clock::now();
    for (std::size_t k = 0; k < slots.size(); ++k) add_pair(k);
    for (std::size_t k = 0; k < wall_slots.size(); ++k) add_wall(k);
  }
  energy.viscous_dissipated += dn;
  for (std::size_t k = 0; k < walls.size(); ++k) {
    // work by the wall on the particles: - force on the wall . its displacement (trapezoid)
    energy.work_walls -= 0.5 * (wall_force_prev[k] + walls[k].force).dot(wall_disp[k]);
    wall_force_prev[k] = walls[k].force;
    wall_disp[k] = Vec3::Zero();
  }
  // Gravity, applied loads, local damping.
  const double alpha = settings.laws.local_damping;
  double dloc = 0;
  for (std::size_t b = 0; b < n; ++b) {
    if (kind[b] == BodyKind::velocity_driven) {
      energy.work_driven -= 0.5 * (driven_force_prev[b] + contact_force[b]).dot(driven_disp[b]);
      driven_force_prev[b] = contact_force[b];
      driven_disp[b] = Vec3::Zero();
    }
    Vec3 f = contact_force[b];
    Vec3 t = torque[b];
    if (moves(kind[b])) {
      f += settings.gravity / inv_mass[b];
      if (kind[b] == BodyKind::force_driven) {
        f += applied_force[b];
        t += applied_torque[b];
      }
      if (alpha > 0) {
        for (int k = 0; k < 3; ++k) {
          if (v[b][k] != 0) {
            const double fd = alpha * std::abs(f[k]);
            f[k] -= std::copysign(fd, v[b][k]);
            dloc += fd * std::abs(v[b][k]) * dt_used;
          }
          if (omega[b][k] != 0) {
            const double td = alpha * std::abs(t[k]);
            t[k] -= std::copysign(td, omega[b][k]);
            dloc += td * std::abs(omega[b][k]) * dt_used;
          }
        }
      }
    }
    force[b] = f;
    torque[b] = t;
  }
  energy.local_damping_dissipated += dloc;
  profile.laws += seconds_since(t0);
}

void World::Impl::integrate_first_half(double h) {
  const std::size_t n = x.size();
  parallel_range(settings.threads, n, 256, [&](std::size_t lo, std::size_t hi, int) {
    for (std::size_t b = lo; b < hi; ++b) {
      switch (kind[b]) {
        case BodyKind::fixed: break;
        case BodyKind::velocity_driven:
          x[b] += h * v[b];
          driven_disp[b] += h * v[b];
          rotate_world(q[b], omega[b], h);
          rot[b] = rotation_matrix(q[b]);
          break;
        default: {
          v[b] += (0.5 * h * inv_mass[b]) * force[b];
          x[b] += h * v[b];
          if (isotropic[b]) {
            Vec3 l(p[b][1], p[b][2], p[b][3]);
            l += 0.5 * h * torque[b];
            p[b] = {0, l[0], l[1], l[2]};
            omega[b] = l / inertia[b][0];
            // a sphere's orientation enters no contact: turned only when
            // asked (WorldSettings::sphere_orientation), and its rotation
            // matrix never (pose() makes it from q)
            const bool sphere = shape_kind[b] == ShapeKind::sphere;
            if (!sphere || settings.sphere_orientation) rotate_world(q[b], omega[b], h);
            if (!sphere) rot[b] = rotation_matrix(q[b]);
          } else {
            kick_conjugate_momentum(q[b], p[b], rot[b].transpose() * torque[b], 0.5 * h);
            no_squish_free_rotation(q[b], p[b], inertia[b], h);
            rot[b] = rotation_matrix(q[b]);
            omega[b] = rot[b] * body_angular_momentum(q[b], p[b]).cwiseQuotient(inertia[b]);
          }
        }
      }
    }
  });
  for (std::size_t k = 0; k < walls.size(); ++k) {
    walls[k].centre += h * walls[k].velocity;
    wall_disp[k] += h * walls[k].velocity;
  }
}

void World::Impl::integrate_second_half(double h) {
  parallel_range(settings.threads, x.size(), 256, [&](std::size_t lo, std::size_t hi, int) {
    for (std::size_t b = lo; b < hi; ++b) {
      if (!moves(kind[b])) continue;
      v[b] += (0.5 * h * inv_mass[b]) * force[b];
      if (isotropic[b]) {
        Vec3 l(p[b][1], p[b][2], p[b][3]);
        l += 0.5 * h * torque[b];
        p[b] = {0, l[0], l[1], l[2]};
        omega[b] = l / inertia[b][0];
      } else {
        kick_conjugate_momentum(q[b], p[b], rot[b].transpose() * torque[b], 0.5 * h);
        omega[b] = rot[b] * body_angular_momentum(q[b], p[b]).cwiseQuotient(inertia[b]);
      }
    }
  });
}

void World::Impl::check_limits() const {
  const auto& lim = settings.limits;
  for (std::uint32_t b = 0; b < x.size(); ++b) {
    if (!moves(kind[b])) continue;
    auto fail = [&](const std::string& what) {
      std::ostringstream os;
      os << "blow-up at step " << steps << ": body " << b << " " << what
         << " (reduce dt, check stiffness/damping, or raise the limits)";
      throw BlowUpError(os.str(), b, steps);
    };
    // One finite test for x and the force (a sum is finite only where every
    // term is, short of an overflow that the exact test below tells apart);
    // the speeds compared squared, which a NaN fails as well.
    const double vmax2 = lim.max_speed * lim.max_speed;  // squared: no root unless it fails
    const double v2 = v[b].squaredNorm(), w2r2 = omega[b].squaredNorm() * radius[b] * radius[b];
    if (std::isfinite(x[b].sum() + force[b].sum() + v2 + w2r2) && v2 <= vmax2 && w2r2 <= vmax2) continue;
    if (!x[b].allFinite() || !v[b].allFinite() || !omega[b].allFinite() || !force[b].allFinite())
      fail("has a non-finite position, velocity or force");
    if (v2 > vmax2) fail("speed " + std::to_string(v[b].norm()) + " m/s exceeds " + std::to_string(lim.max_speed));
    if (w2r2 > vmax2)
      fail("rotational speed |omega| r = " + std::to_string(omega[b].norm() * radius[b]) + " m/s exceeds " +
           std::to_string(lim.max_speed));
  }
  if (overlap_violation >= 0) {
    const auto k = static_cast<std::size_t>(overlap_violation);
    const bool pass = k >= slots.size();
    const PairSlot& s = pass ? wall_slots[k - slots.size()] : slots[k];
    const double r = pass ? radius[s.b] : std::min(radius[s.a], radius[s.b]);
    std::ostringstream os;
    os << "blow-up at step " << steps << ": overlap " << s.depth << " m of body " << s.b << " with "
       << (pass ? "wall " : "body ") << s.a << " exceeds " << lim.max_overlap_fraction << " x bounding radius " << r
       << " m";
    throw BlowUpError(os.str(), s.b, steps);
  }
}

void World::step(std::int64_t n) {
  auto& w = *impl_;
  if (n <= 0) return;
  const double h = w.dt();
  if (!(h > 0) || !std::isfinite(h))
    throw std::invalid_argument("World::step: no time step (no free bodies and dt = 0): set settings.dt");
  if (w.settings.dt > 0) {
    // A fixed step is checked against the critical one of the current bodies
    // (an automatic step is safety x critical, safety <= 1).
    const TimeStepEstimate e = w.estimate();
    const double limit = w.settings.limits.max_dt_fraction * e.critical;
    if (std::isfinite(e.critical) && h > limit) {
      std::ostringstream os;
      os.precision(4);
      os << "time step too large at step " << w.steps << ": dt = " << h << " s is " << h / e.critical
         << " x the critical step " << e.critical << " s (" << e.limiting
         << "); the explicit integrator is unstable above it: lower settings.dt, use dt = 0 (automatic), or raise "
            "limits.max_dt_fraction (now "
         << w.settings.limits.max_dt_fraction << ")";
      throw BlowUpError(os.str(), e.limiting_body, w.steps);
    }
  }
  w.zeta = damping_ratio_from_restitution(w.settings.laws.restitution);
  auto body = [&] {
    for (std::int64_t k = 0; k < n; ++k) {
      const auto t0 = Clock::now();
      w.dt_used = h;
      if (!w.forces_valid) {
        // Refresh forces after a change of state: dt 0 so that springs and
        // dissipation sums are not advanced twice.
        if (w.list_expired()) w.rebuild_list();
        w.dt_used = 0;
        w.evaluate_forces();
        w.dt_used = h;
        w.forces_valid = true;
      }
      auto t1 = Clock::now();
      w.integrate_first_half(h);
      w.profile.integration += seconds_since(t1);
      if (w.list_expired()) w.rebuild_list();
      w.evaluate_forces();
      t1 = Clock::now();
      w.integrate_second_half(h);
      w.time += h;
      ++w.steps;
      w.check_limits();
      w.profile.integration += seconds_since(t1);
      ++w.profile.steps;
      w.profile.total += seconds_since(t0);
    }
  };
  if (w.settings.threads > 1) {
    tbb::task_arena arena(w.settings.threads);
    arena.execute(body);
  } else {
    body();
  }
}

void World::refresh_forces() {
  auto& w = *impl_;
  if (w.list_expired()) w.rebuild_list();
  w.zeta = damping_ratio_from_restitution(w.settings.laws.restitution);
  w.dt_used = 0;
  w.evaluate_forces();
  w.forces_valid = true;
}

}  // namespace polydem
