#pragma once
// The gradation report of a generated library: a CSV table, an SVG plot and a
// text table, all from GradationReport (gradation/generator.hpp).
#include <iosfwd>
#include <string>

#include "polydem/gradation/generator.hpp"

namespace polydem {

/// One row per class plus "total" (and "finer" for re-sieved mass below the
/// smallest class). Columns (masses in kg, sizes in mm, errors in % of target):
/// class, upper_mm, lower_mm, target_fraction, target_kg, then for each mode m
/// in none, paper, exact: m_count, m_kg, m_error_pct (paper also
/// paper_predicted_kg = nominal mass times (1 - P)) and m_estimated (1 where the
/// mass includes estimated, unbuilt particles), then library_kg (the chosen
/// mode) and library_by_sieve_kg (the library re-binned by sieve size).
void write_report_csv(const GradationReport& r, std::ostream& out);

/// Cumulative mass passing [% of the target total] against size [mm, log
/// scale]: the target curve and the achieved curve of each correction mode,
/// plus the library re-binned by sieve size.
void write_report_svg(const GradationReport& r, std::ostream& out);

/// Human-readable table for the terminal.
std::string format_report(const GradationReport& r);

}  // namespace polydem
