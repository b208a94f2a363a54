#include "polydem/scenes/shear_checkpoint.hpp"

#include "polydem/io/checkpoint.hpp"
#include "result_fields.hpp"

namespace polydem {

namespace {

constexpr int kVersion = 4;

void put_vec(ByteWriter& w, const Vec3& v) { w.put(v.x()), w.put(v.y()), w.put(v.z()); }
Vec3 get_vec(ByteReader& r) {
  const double x = r.get<double>(), y = r.get<double>(), z = r.get<double>();
  return {x, y, z};
}

void put_world(ByteWriter& w, const World& world) { w.put_vector(world.save()); }
void get_world(ByteReader& r, World& world) { world.restore(r.get_vector<std::byte>()); }

void put_result(ByteWriter& w, const StressResult& r) {
  detail::put_fields<StressResult>(w, r, detail::kStressFields);
  w.put(r.nominal), w.put(r.corrected), w.put(r.loading);
  w.put_vector(r.series);
  w.put_string(r.failure);
}

StressResult get_result(ByteReader& r) {
  StressResult x;
  detail::get_fields<StressResult>(r, x, detail::kStressFields);
  x.nominal = r.get<CurveFigures>(), x.corrected = r.get<CurveFigures>(), x.loading = r.get<LoadingReport>();
  x.series = r.get_vector<ShearRecord>();
  x.failure = r.get_string();
  return x;
}

}  // namespace

void save_prepared_sample(const PreparedSample& s, const std::string& path) {
  ByteWriter w;
  put_world(w, s.world);
  w.put(s.walls);
  w.put(s.representation);
  w.put<std::uint64_t>(s.particles);
  for (double v : {s.solid_volume, s.d50, s.d_max, s.dt, s.height, s.void_ratio, s.placement_scale,
                   s.placement_solid_fraction, s.growth_unbalanced_ratio, s.growth_wall_s, s.growth_friction})
    w.put(v);
  w.put(s.growth_steps);
  w.put_string(s.dt_limit);
  write_checkpoint(path, "prepared-sample", kVersion, w.bytes());
}

PreparedSample load_prepared_sample(const std::string& path) {
  const std::vector<std::byte> bytes = read_checkpoint(path, "prepared-sample", kVersion);
  ByteReader r(bytes, path);
  PreparedSample s;
  try {
    get_world(r, s.world);
  } catch (const std::exception& e) {
    r.fail(std::string("engine state: ") + e.what());
  }
  s.walls = r.get<ShearBoxWalls>();
  s.representation = r.get<Representation>();
  s.particles = r.get<std::uint64_t>();
  for (double* v : {&s.solid_volume, &s.d50, &s.d_max, &s.dt, &s.height, &s.void_ratio, &s.placement_scale,
                    &s.placement_solid_fraction, &s.growth_unbalanced_ratio, &s.growth_wall_s, &s.growth_friction})
    *v = r.get<double>();
  s.growth_steps = r.get<std::int64_t>();
  s.dt_limit = r.get_string();
  if (!r.at_end()) r.fail("trailing bytes");
  return s;
}

void save_stress_run(const StressRun& run, const std::string& path) {
  ByteWriter w;
  w.put(run.stage);
  put_world(w, run.world);
  w.put(run.walls);
  put_result(w, run.result);
  w.put(run.loading_step), w.put(run.shear_step), w.put(run.shear_steps);
  w.put_vector(run.recent);
  w.put(run.loaded), w.put(run.plate_stiffness), w.put(run.plate_z0), w.put(run.offset0);
  put_vec(w, run.interval.lower), put_vec(w, run.interval.upper), put_vec(w, run.interval.plate);
  w.put(run.interval_samples), w.put(run.max_work), w.put(run.elapsed_s);
  write_checkpoint(path, "shear-stress-run", kVersion, w.bytes());
}

StressRun load_stress_run(const std::string& path) {
  const std::vector<std::byte> bytes = read_checkpoint(path, "shear-stress-run", kVersion);
  ByteReader r(bytes, path);
  StressRun run;
  run.stage = r.get<StressRun::Stage>();
  if (run.stage > StressRun::Stage::done) r.fail("unknown stage");
  try {
    get_world(r, run.world);
  } catch (const std::exception& e) {
    r.fail(std::string("engine state: ") + e.what());
  }
  run.walls = r.get<ShearBoxWalls>();
  run.result = get_result(r);
  run.loading_step = r.get<std::int64_t>(), run.shear_step = r.get<std::int64_t>();
  run.shear_steps = r.get<std::int64_t>();
  run.recent = r.get_vector<StressRun::LoadSample>();
  run.loaded = r.get<bool>(), run.plate_stiffness = r.get<double>(), run.plate_z0 = r.get<double>();
  run.offset0 = r.get<double>();
  run.interval.lower = get_vec(r), run.interval.upper = get_vec(r), run.interval.plate = get_vec(r);
  run.interval_samples = r.get<int>(), run.max_work = r.get<double>(), run.elapsed_s = r.get<double>();
  if (!r.at_end()) r.fail("trailing bytes");
  return run;
}

}  // namespace polydem
