#!/bin/bash
# One seed of the Table 1 sphere study in LIGGGHTS 3.8, on the sample that
# polyshear prepared (README.md beside this file):
#   run_seed.sh K WORK [POLYDEM_BIN]
# makes WORK/table1-sphere-sK.polylib (polygen, seed K), runs polyshear's
# preparation with the sample exported (WORK/prep-sK/prepared.csv) and its
# full study (WORK/polydem-sK, the summary that the LIGGGHTS case takes dt,
# shear rate, servo stiffness and loading steps from), then loads and shears
# the same sample at the four stresses in LIGGGHTS (WORK/liggghts-sK) and fits
# it (WORK/liggghts-sK/fit.json). Steps already done are skipped.
set -euo pipefail
k=${1:?usage: run_seed.sh K WORK [POLYDEM_BIN]}
work=${2:?usage: run_seed.sh K WORK [POLYDEM_BIN]}
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../../../.." && pwd)
bin=${3:-$root/build/bin}
command -v liggghts >/dev/null || { echo "run_seed.sh: liggghts not found (apt-get install --no-install-recommends liggghts)" >&2; exit 2; }
mkdir -p "$work"
lib=$work/table1-sphere-s$k.polylib
scene=$root/samples/shear/table1-sphere.toml
common=(--set time.threads=1 --set output.vtk=false --set packing.seed=$k)
[ -f "$lib" ] || "$bin/polygen" generate --gradation "$root/samples/gradation/table1.toml" --representation sphere \
  --box 0.3x0.3x0.2 --void-ratio 0.35 --seed "$k" -o "$lib"
[ -f "$work/polydem-s$k/summary.json" ] || "$bin/polyshear" "$scene" --library "$lib" -o "$work/polydem-s$k" \
  "${common[@]}" --set output.sample_csv=true -q
case=$work/liggghts-s$k
[ -f "$case/sample.data" ] || python3 "$here/make_case.py" "$work/polydem-s$k" "$case" \
  --stress 50 --stress 100 --stress 150 --stress 200
for s in 50 100 150 200; do
  if [ ! -f "$case/done_${s}kpa" ]; then
    (cd "$case" && liggghts -in "in.shear_${s}kpa" -log "log_${s}kpa.liggghts" > /dev/null)
    touch "$case/done_${s}kpa"
  fi
done
solid=$(python3 -c "import json; print(json.load(open('$work/polydem-s$k/summary.json'))['sample']['solid_volume_m3'])")
python3 "$here/fit.py" "$case" --solid-volume "$solid" --json "$case/fit.json"
