#!/usr/bin/env bash
# polyshear study on a miniature study (tiny spheres, two knobs, one seed):
# every setting runs once, the reference once for both knobs, each run gets
# the options its setting names, the angles in the tables follow from each
# run's own summary.json, a second invocation reuses every run (same table,
# byte for byte), and a bad study file is refused naming the key.
# Usage: trade_study.sh BIN_DIR SOURCE_DIR
set -euo pipefail
bin=$1 src=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
sed -e 's/^max_shear_displacement = .*/max_shear_displacement = 0.002/' \
    -e 's/^normal_stress_kpa = .*/normal_stress_kpa = [100]/' \
    "$src/samples/shear/tiny.toml" > "$work/scene.toml"
cat > "$work/study.toml" <<TOML
title = "miniature study"
[study]
scene = "scene.toml"
gradation = "$src/samples/gradation/tiny.toml"
normal_stress_kpa = 100
seeds = [3]
[reference.polygen]
box = "0.08x0.08x0.06"
void-ratio = 0.6
min-size = 20
representation = "sphere"
[[knob]]
name = "time step"
finest = "0.1"
  [[knob.setting]]
  label = "0.1"
  reference = true
  [[knob.setting]]
  label = "0.2"
  scene = { "time.safety" = 0.2 }
[[knob]]
name = "particles"
finest = "sphere"
  [[knob.setting]]
  label = "sphere"
  reference = true
  [[knob.setting]]
  label = "clump 2"
  polygen = { representation = "clump", clump-spheres = 2 }
TOML
"$bin/polyshear" study "$work/study.toml" -o "$work/out" -q
for f in tradeoff.md tradeoff.csv runs.csv tradeoff_time_step.svg tradeoff_particles.svg; do
  test -s "$work/out/$f" || { echo "missing $f"; exit 1; }
done
# Three runs: the shared reference, time step 0.2, clump 2.
runs=$(find "$work/out/runs" -name summary.json | wc -l)
[[ $runs == 3 ]] || { echo "expected 3 runs, found $runs"; exit 1; }
grep -q '"time.safety=0.2"' "$work/out/runs/time_step/0.2/seed-3/run/summary.json" ||
  { echo "the 0.2 run did not get --set time.safety=0.2"; exit 1; }
grep -q '"representation": "clump"' "$work/out/runs/particles/clump_2/seed-3/run/summary.json" ||
  { echo "the clump run did not run clumps"; exit 1; }
grep -q '"packing.seed=3"' "$work/out/runs/reference/seed-3/run/summary.json" || { echo "seed not passed"; exit 1; }
# Peak angle = atan(tau_peak / sigma) from each summary, and the mobilised
# peak from each series, against runs.csv.
field() { sed -n "s/.*\"$2\": \([-0-9.e+]*\).*/\1/p" "$1" | head -1; }
while IFS=, read -r knob setting seed ok particles dt steps lib wall cpu rss ps loaded peak res mpeak rest; do
  [[ $knob == knob ]] && continue
  dir=$work/out/runs/reference/seed-3
  [[ $knob == "time step" ]] && dir=$work/out/runs/time_step/0.2/seed-3
  [[ $knob == particles ]] && dir=$work/out/runs/particles/clump_2/seed-3
  tau=$(field "$dir/run/summary.json" peak_shear_stress_kpa)
  expect=$(echo "a($tau / 100) * 45 / a(1)" | bc -l)
  diff=$(echo "d = $peak - $expect; if (d < 0) d = -d; d < 0.0001" | bc -l)
  echo "$knob / $setting: peak angle $peak deg, atan(tau/sigma) = $expect"
  [[ $diff == 1 ]] || { echo "peak angle of $knob / $setting does not follow from its summary"; exit 1; }
  # Mobilised peak: max atan(tau / sigma_plate) over the rows of the series
  # (columns 3 and 4) where the plate carries more than half the target.
  mob=$(awk -F, 'NR > 1 && $4 > 50 { a = atan2($3, $4) * 45 / atan2(1, 1); if (!n++ || a > m) m = a } END { printf "%.9f", m }' \
        "$dir/run/stress_100kpa.csv")
  diff=$(echo "d = $mpeak - $mob; if (d < 0) d = -d; d < 0.0001" | bc -l)
  echo "  mobilised peak $mpeak deg, from the series $mob"
  [[ $diff == 1 ]] || { echo "mobilised peak of $knob / $setting does not follow from its series"; exit 1; }
  [[ $ok == 1 ]] || { echo "$knob / $setting failed"; exit 1; }
done < "$work/out/runs.csv"
# A second invocation reuses every run.
cp "$work/out/tradeoff.csv" "$work/first.csv"
start=$(date +%s)
"$bin/polyshear" study "$work/study.toml" -o "$work/out" -q
cmp "$work/first.csv" "$work/out/tradeoff.csv" || { echo "rerun changed the table"; exit 1; }
(( $(date +%s) - start < 20 )) || { echo "rerun did not reuse the runs"; exit 1; }
# A setting whose options change runs again; the others are reused.
before=$(stat -c %Y "$work/out/runs/reference/seed-3/run/summary.json")
sed -i 's/"time.safety" = 0.2/"time.safety" = 0.3/' "$work/study.toml"
"$bin/polyshear" study "$work/study.toml" -o "$work/out" -q
grep -q '"time.safety=0.3"' "$work/out/runs/time_step/0.2/seed-3/run/summary.json" ||
  { echo "the changed setting was not run again"; exit 1; }
[[ $(stat -c %Y "$work/out/runs/reference/seed-3/run/summary.json") == "$before" ]] ||
  { echo "the unchanged reference was run again"; exit 1; }
# Bad study files: exit 2, the key named.
sed 's/^seeds = .*/seeds = []/' "$work/study.toml" > "$work/bad.toml"
set +e
msg=$("$bin/polyshear" study "$work/bad.toml" -o "$work/bad" -q 2>&1); rc=$?
set -e
[[ $rc == 2 && $msg == *"study.seeds"* ]] || { echo "bad seeds: rc $rc: $msg"; exit 1; }
sed 's/^finest = "sphere"/finest = "cube"/' "$work/study.toml" > "$work/bad.toml"
set +e
msg=$("$bin/polyshear" study "$work/bad.toml" -o "$work/bad" -q 2>&1); rc=$?
set -e
[[ $rc == 2 && $msg == *"finest: 'cube' is not one of its settings"* ]] || { echo "bad finest: rc $rc: $msg"; exit 1; }
echo "trade study: ok"
