// Narrowphase cost per pair on cut-sphere particles (40-200 vertices).
//   build/bin/bench_narrowphase --benchmark_min_time=0.2
// Pairs: random poses, shallow overlap (depth ~1e-3 of the size, as in a
// packing), near separated pairs (gap ~1e-3), persistent contacts that move a
// little every step with the pair's ContactCache reused. With libccd found at
// configure time the same pairs also run through ccdGJKPenetration and
// ccdMPRPenetration, and the depth difference to polydem is reported.
// The contact laws' cost per pair: the `volume` law (exact overlap, force and
// torques) against collide() + contact_manifold(), cold and on the
// persistent path.
#include <benchmark/benchmark.h>

#include <cmath>
#include <vector>

#include "polydem/contact/convex_contact.hpp"
#include "polydem/contact/manifold.hpp"
#include "polydem/contact/overlap.hpp"
#include "polydem/contact/volume_law.hpp"
#include "polydem/geometry/cut_particle.hpp"
#include "polydem/util/random.hpp"

#ifdef POLYDEM_HAVE_LIBCCD
#include <ccd/ccd.h>
#endif

using namespace polydem;

namespace {

Mat3 random_rotation(Random& rng) {
  Eigen::Quaterniond q(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1));
  return q.normalized().toRotationMatrix();
}
Vec3 random_unit(Random& rng) {
  const double z = rng.uniform(-1, 1), phi = rng.uniform(0, 2 * M_PI), s = std::sqrt(1 - z * z);
  return {s * std::cos(phi), s * std::sin(phi), z};
}
double extent(const ConvexShape& s, const Mat3& R, const Vec3& d) {
  double h = -INFINITY;
  for (const Vec3& v : s.vertices) h = std::max(h, d.dot(R * v));
  return h;
}

struct Pair {
  const ConvexShape* a;
  const ConvexShape* b;
  Pose pa, pb;
};

struct Setup {
  std::vector<CutParticle> particles;
  std::vector<Pair> overlapping, separated;
  static constexpr int kSteps = 64;
  std::vector<std::vector<Pose>> paths;  // per overlapping pair: B's pose over kSteps steps

  Setup() {
    for (int level : {1, 2}) {
      ParticleSpec spec;
      spec.sphere = {SphereTessellation::icosphere, level, SphereFit::inscribed};
      spec.curved_volume = false;
      const ParticleFactory f(spec);
      for (std::uint64_t s = 0; s < 16; ++s) particles.push_back(f.make(0.01, 1000 + s));
    }
    Random rng(7);
    auto make = [&](double rel_overlap) {
      const ConvexShape& a = particles[rng.below(particles.size())].shape;
      const ConvexShape& b = particles[rng.below(particles.size())].shape;
      Pair p{&a, &b, {random_rotation(rng), Vec3::Zero()}, {random_rotation(rng), Vec3::Zero()}};
      const Vec3 u = random_unit(rng);
      const double scale = a.bounding_radius + b.bounding_radius;
      p.pb.position = (extent(a, p.pa.rotation, u) + extent(b, p.pb.rotation, -u) - rel_overlap * scale) * u;
      return p;
    };
    // Overlap of the extents along the placement direction does not imply
    // intersection: keep only pairs that do penetrate.
    ContactWorkspace ws;
    while (overlapping.size() < 256) {
      const Pair p = make(2e-3);
      if (collide(*p.a, p.pa, *p.b, p.pb, ws).status == ContactStatus::penetrating) overlapping.push_back(p);
    }
    for (int i = 0; i < 256; ++i) separated.push_back(make(-1e-3));
    // Persistent motion: B drifts and spins slowly (relative displacement per
    // step 1e-6 of the size, rotation 1e-5 rad), staying in contact.
    for (const Pair& p : overlapping) {
      std::vector<Pose> path;
      const Vec3 v = random_unit(rng) * 1e-6 * (p.a->bounding_radius + p.b->bounding_radius);
      const Eigen::AngleAxisd w(1e-5, random_unit(rng));
      Pose q = p.pb;
      for (int s = 0; s < kSteps; ++s) {
        path.push_back(q);
        q.position += v;
        q.rotation = w.toRotationMatrix() * q.rotation;
      }
      paths.push_back(path);
    }
  }
  static const Setup& get() {
    static const Setup s;
    return s;
  }
};

void BM_ColdGjkEpa(benchmark::State& state) {
  const Setup& s = Setup::get();
  ContactWorkspace ws;
  std::size_t i = 0;
  for (auto _ : state) {
    const Pair& p = s.overlapping[i++ % s.overlapping.size()];
    benchmark::DoNotOptimize(collide(*p.a, p.pa, *p.b, p.pb, ws).distance);
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_ColdGjkEpa);

void BM_WarmPersistentContact(benchmark::State& state) {
  const Setup& s = Setup::get();
  ContactWorkspace ws;
  std::vector<ContactCache> caches(s.overlapping.size());
  for (std::size_t k = 0; k < caches.size(); ++k) {
    const Pair& p = s.overlapping[k];
    collide(*p.a, p.pa, *p.b, p.pb, caches[k], ws);
  }
  std::size_t i = 0, cached = 0;
  for (auto _ : state) {
    const std::size_t k = i % s.overlapping.size();
    const int step = static_cast<int>((i / s.overlapping.size()) % Setup::kSteps);
    ++i;
    const Pair& p = s.overlapping[k];
    const ConvexContact c = collide(*p.a, p.pa, *p.b, s.paths[k][step], caches[k], ws);
    cached += c.from_cache;
    benchmark::DoNotOptimize(c.distance);
  }
  state.counters["cached_fraction"] = static_cast<double>(cached) / state.iterations();
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_WarmPersistentContact);

void BM_SeparatedNearCold(benchmark::State& state) {
  const Setup& s = Setup::get();
  ContactWorkspace ws;
  std::size_t i = 0;
  for (auto _ : state) {
    const Pair& p = s.separated[i++ % s.separated.size()];
    benchmark::DoNotOptimize(collide(*p.a, p.pa, *p.b, p.pb, ws).distance);
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_SeparatedNearCold);

void BM_SeparatedNearWarm(benchmark::State& state) {
  const Setup& s = Setup::get();
  ContactWorkspace ws;
  std::vector<ContactCache> caches(s.separated.size());
  for (std::size_t k = 0; k < caches.size(); ++k) {
    const Pair& p = s.separated[k];
    collide(*p.a, p.pa, *p.b, p.pb, caches[k], ws);
  }
  std::size_t i = 0;
  for (auto _ : state) {
    const std::size_t k = i++ % s.separated.size();
    const Pair& p = s.separated[k];
    benchmark::DoNotOptimize(collide(*p.a, p.pa, *p.b, p.pb, caches[k], ws).distance);
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_SeparatedNearWarm);

void BM_Manifold(benchmark::State& state) {
  const Setup& s = Setup::get();
  ContactWorkspace ws;
  std::vector<ConvexContact> contacts;
  for (const Pair& p : s.overlapping) contacts.push_back(collide(*p.a, p.pa, *p.b, p.pb, ws));
  std::size_t i = 0;
  for (auto _ : state) {
    const std::size_t k = i++ % s.overlapping.size();
    const Pair& p = s.overlapping[k];
    benchmark::DoNotOptimize(contact_manifold(*p.a, p.pa, *p.b, p.pb, contacts[k], ws).count);
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_Manifold);

// contact_manifold alone on the persistent path: the contacts of the moving
// pairs are found first; the timed loop reuses each pair's ContactCache (the
// manifold's face hints) from step to step.
void BM_ManifoldPersistent(benchmark::State& state) {
  const Setup& s = Setup::get();
  ContactWorkspace ws;
  std::vector<ContactCache> caches(s.overlapping.size());
  std::vector<ConvexContact> contacts;  // [step * pairs + k]
  for (int step = 0; step < Setup::kSteps; ++step)
    for (std::size_t k = 0; k < s.overlapping.size(); ++k) {
      const Pair& p = s.overlapping[k];
      contacts.push_back(collide(*p.a, p.pa, *p.b, s.paths[k][step], caches[k], ws));
    }
  std::size_t i = 0;
  for (auto _ : state) {
    const std::size_t k = i % s.overlapping.size();
    const std::size_t step = (i / s.overlapping.size()) % Setup::kSteps;
    ++i;
    const Pair& p = s.overlapping[k];
    const ConvexContact& c = contacts[step * s.overlapping.size() + k];
    benchmark::DoNotOptimize(contact_manifold(*p.a, p.pa, *p.b, s.paths[k][step], c, caches[k], ws).count);
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_ManifoldPersistent);

void BM_ExactOverlap(benchmark::State& state) {
  const Setup& s = Setup::get();
  ContactWorkspace ws;
  std::size_t i = 0;
  for (auto _ : state) {
    const Pair& p = s.overlapping[i++ % s.overlapping.size()];
    benchmark::DoNotOptimize(exact_overlap(*p.a, p.pa, *p.b, p.pb, ws).volume);
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_ExactOverlap);

// The laws' geometric cost per pair (the force arithmetic is negligible).
void BM_CollideAndManifoldCold(benchmark::State& state) {
  const Setup& s = Setup::get();
  ContactWorkspace ws;
  std::size_t i = 0;
  for (auto _ : state) {
    const Pair& p = s.overlapping[i++ % s.overlapping.size()];
    const ConvexContact c = collide(*p.a, p.pa, *p.b, p.pb, ws);
    benchmark::DoNotOptimize(contact_manifold(*p.a, p.pa, *p.b, p.pb, c, ws).count);
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_CollideAndManifoldCold);

void BM_CollideAndManifoldWarm(benchmark::State& state) {
  const Setup& s = Setup::get();
  ContactWorkspace ws;
  std::vector<ContactCache> caches(s.overlapping.size());
  for (std::size_t k = 0; k < caches.size(); ++k) {
    const Pair& p = s.overlapping[k];
    collide(*p.a, p.pa, *p.b, p.pb, caches[k], ws);
  }
  std::size_t i = 0;
  for (auto _ : state) {
    const std::size_t k = i % s.overlapping.size();
    const int step = static_cast<int>((i / s.overlapping.size()) % Setup::kSteps);
    ++i;
    const Pair& p = s.overlapping[k];
    const Pose& pb = s.paths[k][step];
    const ConvexContact c = collide(*p.a, p.pa, *p.b, pb, caches[k], ws);
    benchmark::DoNotOptimize(contact_manifold(*p.a, p.pa, *p.b, pb, c, caches[k], ws).count);
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_CollideAndManifoldWarm);

void BM_VolumeLaw(benchmark::State& state) {
  const Setup& s = Setup::get();
  ContactWorkspace ws;
  const VolumeLaw law = VolumeLaw::matching(1e5, 1e-5);
  std::size_t i = 0, active = 0;
  for (auto _ : state) {
    const Pair& p = s.overlapping[i++ % s.overlapping.size()];
    const VolumeContact c = volume_contact(*p.a, p.pa, *p.b, p.pb, law, ws);
    active += c.active;
    benchmark::DoNotOptimize(c.force);
  }
  state.counters["active_fraction"] = static_cast<double>(active) / state.iterations();
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_VolumeLaw);

void BM_VolumeLawWall(benchmark::State& state) {
  const Setup& s = Setup::get();
  ContactWorkspace ws;
  const VolumeLaw law = VolumeLaw::matching(1e5, 1e-5);
  // Each particle at a random orientation, 2e-3 of its size into the floor.
  std::vector<Pose> poses;
  Random rng(3);
  for (const Pair& p : s.overlapping) {
    const Mat3 R = random_rotation(rng);
    poses.push_back({R, Vec3(0, 0, extent(*p.a, R, -Vec3::UnitZ()) - 2e-3 * p.a->bounding_radius)});
  }
  const Plane floor{Vec3::UnitZ(), 0.0};
  std::size_t i = 0;
  for (auto _ : state) {
    const std::size_t k = i++ % s.overlapping.size();
    benchmark::DoNotOptimize(volume_wall_contact(*s.overlapping[k].a, poses[k], floor, law, ws).force);
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_VolumeLawWall);

#ifdef POLYDEM_HAVE_LIBCCD
struct CcdBody {
  const ConvexShape* shape;
  Pose pose;
  mutable std::uint32_t hint = 0;  // support hint, as polydem gets
};
void ccd_support(const void* obj, const ccd_vec3_t* dir, ccd_vec3_t* out) {
  const CcdBody& b = *static_cast<const CcdBody*>(obj);
  const Vec3 d(dir->v[0], dir->v[1], dir->v[2]);
  const Vec3 p = b.pose.to_world(b.shape->vertices[(b.hint = b.shape->support(b.pose.direction_to_body(d), b.hint))]);
  ccdVec3Set(out, p.x(), p.y(), p.z());
}
void ccd_center(const void* obj, ccd_vec3_t* c) {
  const CcdBody& b = *static_cast<const CcdBody*>(obj);
  ccdVec3Set(c, b.pose.position.x(), b.pose.position.y(), b.pose.position.z());
}
ccd_t ccd_setup() {
  ccd_t ccd;
  CCD_INIT(&ccd);
  ccd.support1 = ccd_support, ccd.support2 = ccd_support;
  ccd.center1 = ccd_center, ccd.center2 = ccd_center;
  ccd.max_iterations = 500;
  ccd.epa_tolerance = 1e-12;
  ccd.mpr_tolerance = 1e-12;
  return ccd;
}

template <bool kMpr>
void BM_Libccd(benchmark::State& state) {
  const Setup& s = Setup::get();
  const ccd_t ccd = ccd_setup();
  ContactWorkspace ws;
  double max_err = 0;
  for (const Pair& p : s.overlapping) {
    CcdBody a{p.a, p.pa}, b{p.b, p.pb};
    ccd_real_t depth;
    ccd_vec3_t dir, pos;
    const int r = kMpr ? ccdMPRPenetration(&a, &b, &ccd, &depth, &dir, &pos)
                       : ccdGJKPenetration(&a, &b, &ccd, &depth, &dir, &pos);
    const double ours = -collide(*p.a, p.pa, *p.b, p.pb, ws).distance;
    const double err = r == 0 ? std::abs(depth - ours) : ours;
    max_err = std::max(max_err, err / (p.a->bounding_radius + p.b->bounding_radius));
  }
  std::size_t i = 0;
  for (auto _ : state) {
    const Pair& p = s.overlapping[i++ % s.overlapping.size()];
    CcdBody a{p.a, p.pa}, b{p.b, p.pb};
    ccd_real_t depth;
    ccd_vec3_t dir, pos;
    if (kMpr) benchmark::DoNotOptimize(ccdMPRPenetration(&a, &b, &ccd, &depth, &dir, &pos));
    else benchmark::DoNotOptimize(ccdGJKPenetration(&a, &b, &ccd, &depth, &dir, &pos));
    benchmark::DoNotOptimize(depth);
  }
  state.counters["max_depth_diff_rel"] = max_err;
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK_TEMPLATE(BM_Libccd, false)->Name("BM_LibccdGjkEpa");
BENCHMARK_TEMPLATE(BM_Libccd, true)->Name("BM_LibccdMpr");
#endif

}  // namespace

BENCHMARK_MAIN();
