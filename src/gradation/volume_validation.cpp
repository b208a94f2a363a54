#include "polydem/gradation/volume_validation.hpp"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include "polydem/util/random.hpp"

namespace polydem {
namespace {

Summary summarize(const std::vector<double>& x) {
  Summary s;
  if (x.empty()) return s;
  double sum = 0;
  for (double v : x) sum += v;  // fixed order: deterministic
  s.mean = sum / x.size();
  double ss = 0;
  for (double v : x) ss += (v - s.mean) * (v - s.mean);
  s.sd = x.size() > 1 ? std::sqrt(ss / (x.size() - 1)) : 0.0;
  s.min = *std::min_element(x.begin(), x.end());
  s.max = *std::max_element(x.begin(), x.end());
  return s;
}

}  // namespace

ValidationResult run_volume_validation(const ValidationSpec& spec) {
  if (spec.particles <= 0) throw std::invalid_argument("validation needs at least one particle");
  if (!(spec.radius > 0)) throw std::invalid_argument("validation radius must be positive");
  const auto start = std::chrono::steady_clock::now();
  ParticleSpec pspec = spec.particle;
  pspec.curved_volume = true;
  const ParticleFactory factory(pspec);

  const auto n = static_cast<std::size_t>(spec.particles);
  std::vector<double> removed(n), curved(n), cuts(n);
  tbb::parallel_for(std::size_t{0}, n, [&](std::size_t i) {
    const CutParticle p = factory.make(spec.radius, stream_seed(spec.seed, i));
    removed[i] = 1.0 - p.props.volume / p.uncut_volume;
    curved[i] = 1.0 - p.curved_volume / p.ball_volume;
    cuts[i] = p.effective_cuts;
  });

  ValidationResult r;
  r.spec = spec;
  r.paper = paper_estimate(mean_zeta(pspec.cuts), pspec.cuts.plane_count);
  r.removed = summarize(removed);
  r.curved_removed = summarize(curved);
  r.implied_coefficient = r.paper.p_all > 0 ? r.removed.mean / r.paper.p_all : 0.0;
  r.curved_implied_coefficient = r.paper.p_all > 0 ? r.curved_removed.mean / r.paper.p_all : 0.0;
  // Mean cap fraction of one plane under the zeta distribution.
  double cap = 0;
  const CutSpec& c = pspec.cuts;
  if (!c.zeta_set.empty()) {
    for (double z : c.zeta_set) cap += cap_volume_fraction(z);
    cap /= c.zeta_set.size();
  } else {
    // zeta uniform on [l, 1]: mean of z^2 (3 - z) / 4.
    const double l = c.l_min;
    auto F = [](double z) { return (z * z * z - z * z * z * z / 4.0) / 4.0; };  // antiderivative of z^2(3-z)/4
    cap = l < 1.0 ? (F(1.0) - F(l)) / (1.0 - l) : cap_volume_fraction(1.0);
  }
  r.independent_caps = c.plane_count * cap;
  double sum_cuts = 0;
  for (double v : cuts) sum_cuts += v;
  r.mean_effective_cuts = sum_cuts / n;
  r.uncut_to_ball = factory.unit_uncut_volume() / (4.0 / 3.0 * std::acos(-1.0));
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

}  // namespace polydem
