#include "polydem/gradation/curve.hpp"

#include <cmath>
#include <sstream>

namespace polydem {
namespace {

std::string where(const GradationCurve& c, std::size_t i) {
  std::ostringstream os;
  os << (c.source.empty() ? std::string("gradation") : c.source);
  if (c.points[i].line > 0) os << ":" << c.points[i].line;
  else os << ": point " << i;
  return os.str();
}

std::string mm(double size_m) {
  std::ostringstream os;
  os << size_m * 1e3 << " mm";
  return os.str();
}

}  // namespace

void validate(const GradationCurve& c) {
  const std::string src = c.source.empty() ? std::string("gradation") : c.source;
  if (c.points.size() < 2)
    throw GradationError(src + ": a gradation needs at least 2 sieves, got " + std::to_string(c.points.size()));
  for (std::size_t i = 0; i < c.points.size(); ++i) {
    const GradationPoint& p = c.points[i];
    std::ostringstream os;
    if (!std::isfinite(p.size) || !(p.size > 0)) {
      os << where(c, i) << ": sieve size " << p.size * 1e3 << " mm: expected a positive finite size";
      throw GradationError(os.str());
    }
    if (!std::isfinite(p.passing) || p.passing < 0 || p.passing > 100) {
      os << where(c, i) << ": passing " << p.passing << " %: expected a percentage in [0, 100]";
      throw GradationError(os.str());
    }
    if (i > 0) {
      const GradationPoint& q = c.points[i - 1];
      if (!(p.size < q.size)) {
        os << where(c, i) << ": sieve size " << mm(p.size) << " after " << mm(q.size)
           << ": expected sizes listed in strictly decreasing order";
        throw GradationError(os.str());
      }
      if (p.passing > q.passing) {
        os << where(c, i) << ": passing " << p.passing << " % at " << mm(p.size) << " exceeds " << q.passing
           << " % at the larger sieve " << mm(q.size) << ": expected passing to decrease with size";
        throw GradationError(os.str());
      }
    }
  }
  if (c.points.front().passing != 100) {
    std::ostringstream os;
    os << where(c, 0) << ": the largest sieve (" << mm(c.points.front().size) << ") passes " << c.points.front().passing
       << " %: expected 100 % (mass above the largest sieve has no size)";
    throw GradationError(os.str());
  }
}

double GradationCurve::passing_at(double size) const {
  if (!(size >= smallest() * (1 - 1e-12) && size <= largest() * (1 + 1e-12))) {
    std::ostringstream os;
    os << "size " << mm(size) << " is outside the gradation curve (" << mm(smallest()) << " .. " << mm(largest()) << ")";
    throw GradationError(os.str());
  }
  for (std::size_t i = 1; i < points.size(); ++i) {
    const GradationPoint& hi = points[i - 1];
    const GradationPoint& lo = points[i];
    if (size >= lo.size) {
      if (size == lo.size) return lo.passing;
      if (size >= hi.size) return hi.passing;
      const double t = std::log(size / lo.size) / std::log(hi.size / lo.size);
      return lo.passing + t * (hi.passing - lo.passing);
    }
  }
  return points.back().passing;
}

GradationCurve table1_gradation() {
  GradationCurve c;
  c.name = "Table 1, sandy pebble soil";
  const double sizes[] = {60, 50, 40, 20, 10, 5, 2, 0.5, 0.075};
  const double passing[] = {100, 95, 90, 70, 52, 40, 25, 17, 7};
  for (int i = 0; i < 9; ++i) c.points.push_back({sizes[i] * 1e-3, passing[i], 0});
  return c;
}

}  // namespace polydem
