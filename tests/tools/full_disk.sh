#!/usr/bin/env bash
# A failed rewrite loses nothing: polyshear --force over an earlier run, with
# writes failing (a file size limit: EFBIG, a stand-in for a full disk; and a
# full tmpfs where mount is permitted), exits non-zero naming the file and
# leaves every result of the earlier run as it was (same bytes, same inode)
# and no temporary file. An output directory that cannot be made is refused.
# Usage: full_disk.sh BIN_DIR SOURCE_DIR
set -euo pipefail
bin=$1 src=$2
work=$(mktemp -d)
mnt=$work/mnt
mounted=0
cleanup() { if ((mounted)); then umount "$mnt"; fi; rm -rf "$work"; }
trap cleanup EXIT
"$bin/polygen" generate --gradation "$src/samples/gradation/tiny.toml" --min-size 20 --box 0.08x0.08x0.06 \
  --void-ratio 0.6 --representation sphere --no-vtk -q -o "$work/tiny.polylib" > /dev/null
sed -e 's/^normal_stress_kpa = .*/normal_stress_kpa = [50]/' \
    -e 's/^max_shear_displacement = .*/max_shear_displacement = 0.002/' \
    -e 's/^every = .*/every = 100/' "$src/samples/shear/tiny.toml" > "$work/scene.toml"
shear() { "$bin/polyshear" "$work/scene.toml" --library "$work/tiny.polylib" -q "$@"; }
# Bytes and inode of every result (a rename gives a new inode).
state() { (cd "$1" && find . -path ./checkpoints -prune -o -type f -printf '%i %p\n' | sort -k2 &&
           find . -path ./checkpoints -prune -o -type f -print0 | sort -z | xargs -0 md5sum); }
fail() { echo "full_disk: $*"; exit 1; }

# expect_failed_rewrite DIR WHAT SHELL-PREFIX: --force over DIR fails naming a
# file in DIR with WHAT, and changes no result.
expect_failed_rewrite() {
  local dir=$1 what=$2 prefix=$3 before rc=0
  before=$(state "$dir")
  (eval "$prefix"; exec "$bin/polyshear" "$work/scene.toml" --library "$work/tiny.polylib" -q -o "$dir" --force) \
    2> "$work/err" || rc=$?
  [[ $rc -ne 0 ]] || fail "$what: exit 0"
  grep -q "cannot write '$dir/.*': $what" "$work/err" || fail "$what: message: $(cat "$work/err")"
  [[ "$(state "$dir")" == "$before" ]] || fail "$what: the earlier results changed"
  if find "$dir" -name '*.tmp.*' | grep -q .; then fail "$what: temporary files left: $(find "$dir" -name '*.tmp.*')"; fi
  echo "full_disk: $what: exit $rc, $(cat "$work/err"); earlier results unchanged"
}

shear -o "$work/run" > /dev/null
[[ -f "$work/run/summary.json" && -f "$work/run/stress_50kpa.csv" ]] || fail "the first run wrote no results"

# A file size limit: the first checkpoint fails. SIGXFSZ ignored, so the write
# fails with EFBIG instead of killing the process.
expect_failed_rewrite "$work/run" "File too large" "ulimit -f 8; trap '' XFSZ"

# A full disk: the earlier run on a small tmpfs, filled up to 4 kB.
if mkdir -p "$mnt" && mount -t tmpfs -o size=2m tmpfs "$mnt" 2> /dev/null; then
  mounted=1
  cp -a "$work/run" "$mnt/run"
  free=$(df --output=avail -B1 "$mnt" | tail -1)
  head -c $((free - 4096)) /dev/zero > "$mnt/fill" || true
  expect_failed_rewrite "$mnt/run" "No space left on device" ":"
  rm "$mnt/fill"
  # With room again the same command replaces them (the checks can fail).
  before=$(state "$mnt/run")
  shear -o "$mnt/run" --force > /dev/null
  [[ "$(state "$mnt/run")" != "$before" ]] || fail "a successful --force replaced nothing"
else
  echo "full_disk: skipped the tmpfs case: mount -t tmpfs is not permitted here"
fi

# Directories that cannot be made: below a regular file, in /proc.
echo x > "$work/plain"
for dir in "$work/plain/run" /proc/polydem-run; do
  rc=0; shear -o "$dir" 2> "$work/err" > /dev/null || rc=$?
  [[ $rc -ne 0 ]] || fail "$dir: exit 0"
  grep -q "$dir: cannot create the run directory" "$work/err" || fail "$dir: message: $(cat "$work/err")"
done
echo "full_disk: polyshear keeps earlier results"
