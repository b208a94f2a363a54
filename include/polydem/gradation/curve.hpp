#pragma once
// A sieve gradation curve: cumulative mass percent passing at sieve sizes.
#include <stdexcept>
#include <string>
#include <vector>

namespace polydem {

/// Bad gradation input (file, line/key, value and what was expected in the message).
struct GradationError : std::invalid_argument {
  using std::invalid_argument::invalid_argument;
};

struct GradationPoint {
  double size = 0;     ///< sieve aperture [m]
  double passing = 0;  ///< cumulative mass passing [%], in [0, 100]
  int line = 0;        ///< line in the source file (0: not from a file)
};

/// Points ordered by strictly decreasing size, passing non-increasing, the
/// first point passing 100 %.
struct GradationCurve {
  std::string source;  ///< file it was read from ("" if built in code)
  std::string name;    ///< optional label
  std::vector<GradationPoint> points;

  double largest() const { return points.front().size; }
  double smallest() const { return points.back().size; }
  /// Percent passing at `size` [m] by linear interpolation in log(size)
  /// between the bracketing sieves (the straight lines of a semi-log plot).
  /// Throws GradationError if size lies outside [smallest(), largest()].
  double passing_at(double size) const;
};

/// Checks the ordering and ranges above; throws GradationError naming the
/// source, the line (or index), the value and what was expected.
void validate(const GradationCurve& curve);

/// Reads a CSV file: one "size_mm, passing_percent" pair per line; blank lines,
/// lines starting with '#' and one non-numeric header line are skipped.
/// Validated; throws GradationError.
GradationCurve read_gradation_csv(const std::string& path);

/// Reads a TOML file with arrays `sizes_mm` and `passing_percent` (optionally
/// inside a [gradation] table) and an optional `name`. Validated; throws
/// GradationError.
GradationCurve read_gradation_toml(const std::string& path);

/// Dispatches on the extension (.csv or .toml).
GradationCurve read_gradation(const std::string& path);

/// The paper's Table 1 (60 .. 0.075 mm).
GradationCurve table1_gradation();

}  // namespace polydem
