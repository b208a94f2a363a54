#pragma once
// The result fields of one normal stress, each named once. summary.json's
// writer and reader, the checkpoint and the trade study's reader all walk
// these tables: a new scalar result is one line in one of them (and its
// member in shear_study.hpp).
#include <cstdint>
#include <span>
#include <variant>

#include <nlohmann/json.hpp>

#include "polydem/io/checkpoint.hpp"
#include "polydem/scenes/shear_study.hpp"

namespace polydem::detail {

/// One scalar member of S and its key in summary.json.
template <class S>
struct Field {
  const char* key;
  std::variant<double S::*, std::int64_t S::*, int S::*, bool S::*> member;
};

inline constexpr Field<CurveFigures> kCurveFields[] = {
    {"peak_shear_stress_kpa", &CurveFigures::peak_shear_stress_kpa},
    {"peak_shear_displacement_m", &CurveFigures::peak_shear_displacement_m},
    {"normal_stress_at_peak_kpa", &CurveFigures::normal_stress_at_peak_kpa},
    {"residual_shear_stress_kpa", &CurveFigures::residual_shear_stress_kpa},
    {"residual_normal_stress_kpa", &CurveFigures::residual_normal_stress_kpa},
};

inline constexpr Field<LoadingReport> kLoadingFields[] = {
    {"converged", &LoadingReport::converged},
    {"steps", &LoadingReport::steps},
    {"window_s", &LoadingReport::window_s},
    {"plate_stress_kpa", &LoadingReport::plate_stress_kpa},
    {"stress_error", &LoadingReport::stress_error},
    {"worst_stress_error", &LoadingReport::worst_stress_error},
    {"plate_speed_over_shear_rate", &LoadingReport::plate_speed_ratio},
    {"horizontal_over_plate_force", &LoadingReport::horizontal_force_ratio},
    {"shear_stress_at_start_kpa", &LoadingReport::shear_stress_kpa},
    {"plate_bodies", &LoadingReport::plate_bodies},
    {"plate_contact_records", &LoadingReport::plate_contacts},
    {"plate_stiffness_n_per_m", &LoadingReport::plate_stiffness},
    {"pre_shear_offset_m", &LoadingReport::pre_shear_offset_m},
};

inline constexpr Field<StressResult> kStressFields[] = {
    {"normal_stress_kpa", &StressResult::normal_stress_kpa},
    {"plane_normal_stress_at_peak_kpa", &StressResult::plane_normal_stress_at_peak_kpa},
    {"wall_vertical_force_at_peak_n", &StressResult::wall_vertical_force_at_peak},
    {"max_dilation_m", &StressResult::max_dilation_m},
    {"max_contraction_m", &StressResult::max_contraction_m},
    {"dilation_after_contraction_m", &StressResult::dilation_after_contraction_m},
    {"void_ratio_after_loading", &StressResult::void_ratio_after_loading},
    {"height_after_loading_m", &StressResult::height_after_loading},
    {"upper_box_height_m", &StressResult::upper_box_height},
    {"shear_rate_m_per_s", &StressResult::shear_rate},
    {"inertial_number", &StressResult::inertial_number},
    {"loading_steps", &StressResult::loading_steps},
    {"loading_converged", &StressResult::loading_converged},
    {"steps", &StressResult::steps},
    {"wall_s", &StressResult::wall_s},
    {"particle_steps_per_s", &StressResult::particle_steps_per_s},
    {"energy_balance_error", &StressResult::energy_balance_error},
};

/// One column of a normal stress's series CSV.
struct SeriesColumn {
  const char* name;
  double (*value)(const ShearRecord&);
};

inline constexpr SeriesColumn kSeriesColumns[] = {
    {"time_s", [](const ShearRecord& s) { return s.time; }},
    {"shear_displacement_m", [](const ShearRecord& s) { return s.shear_displacement; }},
    {"shear_stress_nominal_kpa", [](const ShearRecord& s) { return s.shear_stress_kpa; }},
    {"plate_stress_nominal_kpa", [](const ShearRecord& s) { return s.plate_stress_kpa; }},
    {"shear_stress_corrected_kpa", [](const ShearRecord& s) { return s.shear_stress_corrected_kpa; }},
    {"plate_stress_corrected_kpa", [](const ShearRecord& s) { return s.plate_stress_corrected_kpa; }},
    {"shear_force_n", [](const ShearRecord& s) { return s.shear_force; }},
    {"plate_force_n", [](const ShearRecord& s) { return s.plate_force; }},
    {"plane_normal_stress_nominal_kpa", [](const ShearRecord& s) { return s.plane_normal_stress_kpa; }},
    {"wall_vertical_force_n", [](const ShearRecord& s) { return s.wall_vertical_force; }},
    {"vertical_displacement_m", [](const ShearRecord& s) { return s.vertical_displacement; }},
    {"box_shear_stress_now_kpa", [](const ShearRecord& s) { return s.box_shear_stress_now_kpa; }},
    {"plane_shear_stress_now_kpa", [](const ShearRecord& s) { return s.plane_shear_stress_now_kpa; }},
    {"balance_normal_stress_now_kpa", [](const ShearRecord& s) { return s.balance_normal_stress_now_kpa; }},
    {"plane_normal_stress_now_kpa", [](const ShearRecord& s) { return s.plane_normal_stress_now_kpa; }},
    {"coordination", [](const ShearRecord& s) { return s.coordination; }},
    {"unbalanced_ratio", [](const ShearRecord& s) { return s.unbalanced_ratio; }},
    {"kinetic_j", [](const ShearRecord& s) { return s.energy.kinetic(); }},
    {"elastic_j", [](const ShearRecord& s) { return s.energy.elastic(); }},
    {"friction_dissipated_j", [](const ShearRecord& s) { return s.energy.friction_dissipated; }},
    {"damping_dissipated_j",
     [](const ShearRecord& s) { return s.energy.viscous_dissipated + s.energy.local_damping_dissipated; }},
    {"work_walls_j", [](const ShearRecord& s) { return s.energy.work_walls; }},
    {"energy_balance_j", [](const ShearRecord& s) { return s.energy.balance; }},
};

/// Adds every field of s to the JSON object j.
template <class S>
void put_fields(nlohmann::json& j, const S& s, std::span<const Field<S>> fields) {
  for (const Field<S>& f : fields) std::visit([&](auto m) { j[f.key] = s.*m; }, f.member);
}

/// Reads every field of s from j; throws nlohmann::json's out_of_range
/// naming the key where one is missing.
template <class S>
void get_fields(const nlohmann::json& j, S& s, std::span<const Field<S>> fields) {
  for (const Field<S>& f : fields)
    std::visit([&](auto m) { s.*m = j.at(f.key).template get<std::remove_reference_t<decltype(s.*m)>>(); }, f.member);
}

template <class S>
void put_fields(ByteWriter& w, const S& s, std::span<const Field<S>> fields) {
  for (const Field<S>& f : fields) std::visit([&](auto m) { w.put(s.*m); }, f.member);
}

template <class S>
void get_fields(ByteReader& r, S& s, std::span<const Field<S>> fields) {
  for (const Field<S>& f : fields)
    std::visit([&](auto m) { s.*m = r.get<std::remove_reference_t<decltype(s.*m)>>(); }, f.member);
}

/// A normal stress's object in summary.json's "tests" (the series is in its
/// own CSV file, named by the object's "series").
nlohmann::json stress_result_json(const StressResult& r);
/// The inverse of stress_result_json (without the series).
StressResult stress_result_from_json(const nlohmann::json& j);
/// The name of a normal stress's series file in the run directory.
std::string series_file_name(double normal_stress_kpa);

}  // namespace polydem::detail
