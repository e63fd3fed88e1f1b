#!/usr/bin/env bash
# What brake_model! costs at build time (BENCHMARKS.md, "Compile time").
#
#   bash benches/compile_time.sh            # 3 repetitions, prints the median of each
#   REPS=5 bash benches/compile_time.sh
#
# Measures, in a target dir of its own (COMPILE_TIME_TARGET, default /tmp/squeal-compile-time),
# so that it neither reuses nor disturbs your build:
#   1. model-macros from clean (the proc-macro and its model-core without faer);
#   2. re-building the specs crate (every brake_model! invocation in specs/src), dev and release,
#      after touching it, with every dependency already built;
#   3. the cost of one 66-dof brake: a scratch crate holding only
#      specs/src/heavy_vehicle_air_disc.rs, against the same crate with a hand-written empty
#      struct instead of the macro call (same dependencies), dev and release; the difference is
#      what expanding and compiling one generated model adds to a build.
# Wall-clock seconds with whatever else runs on the machine: read `uptime` beside them.
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
TARGET="${COMPILE_TIME_TARGET:-/tmp/squeal-compile-time}"
REPS="${REPS:-3}"
SCRATCH="$(mktemp -d)"
trap 'rm -rf "$SCRATCH"' EXIT
export CARGO_TARGET_DIR="$TARGET"

now() { date +%s.%N; }

# Median of the wall-clock seconds of REPS runs of "$@" (each preceded by its own setup).
# usage: timed SETUP_CMD -- CMD...
timed() {
  local setup="$1"
  shift 2
  local times=()
  for _ in $(seq "$REPS"); do
    eval "$setup"
    local t0 t1
    t0=$(now)
    "$@" >/dev/null 2>&1
    t1=$(now)
    times+=("$(awk -v a="$t0" -v b="$t1" 'BEGIN {printf "%.3f", b - a}')")
  done
  printf '%s\n' "${times[@]}" | sort -g | awk '{a[NR]=$1} END {printf "%.2f", (NR % 2) ? a[(NR+1)/2] : (a[NR/2] + a[NR/2+1]) / 2}'
}

echo "machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //')"
echo "rustc: $(rustc --version)"
echo "load before: $(uptime | sed 's/.*load average: //')"
echo "target dir: $TARGET, median of $REPS"
echo

cd "$ROOT"
# Everything the measurements below stand on.
cargo build -p specs >/dev/null 2>&1
cargo build -p specs --release >/dev/null 2>&1

t=$(timed "cargo clean -p model-macros >/dev/null 2>&1" -- cargo build -p model-macros)
echo "model-macros from clean (dev):                  ${t} s"
cargo build -p specs >/dev/null 2>&1

nbrakes=$(grep -l '^brake_model!' specs/src/*.rs | wc -l)
t=$(timed "touch specs/src/lib.rs" -- cargo build -p specs)
echo "specs re-build, ${nbrakes} brakes (dev):               ${t} s"
t=$(timed "touch specs/src/lib.rs" -- cargo build -p specs --release)
echo "specs re-build, ${nbrakes} brakes (release):           ${t} s"

# Scratch crates: one generated brake, and the same crate without the macro.
make_crate() {
  local dir="$1"
  mkdir -p "$dir/src"
  cat >"$dir/Cargo.toml" <<EOF
[package]
name = "$(basename "$dir")"
version = "0.0.0"
edition = "2021"

[dependencies]
model-core = { path = "$ROOT/model-core" }
model-macros = { path = "$ROOT/model-macros" }

[workspace]
EOF
  cp "$ROOT/Cargo.lock" "$dir/Cargo.lock"
}
make_crate "$SCRATCH/one_brake"
cp specs/src/heavy_vehicle_air_disc.rs "$SCRATCH/one_brake/src/lib.rs"
make_crate "$SCRATCH/no_brake"
cat >"$SCRATCH/no_brake/src/lib.rs" <<'EOF'
//! The same dependencies as one_brake, no macro call.
#[allow(unused_imports)]
use model_macros::brake_model;
/// Placeholder.
pub struct HeavyVehicleAirDisc;
EOF

for profile in dev release; do
  flag=""
  [ "$profile" = release ] && flag="--release"
  for c in one_brake no_brake; do
    (cd "$SCRATCH/$c" && cargo build --offline $flag >/dev/null 2>&1)
  done
  one=$(cd "$SCRATCH/one_brake" && timed "touch src/lib.rs" -- cargo build --offline $flag)
  none=$(cd "$SCRATCH/no_brake" && timed "touch src/lib.rs" -- cargo build --offline $flag)
  extra=$(awk -v a="$one" -v b="$none" 'BEGIN {print a - b}')
  printf 'one 66-dof brake crate (%s):%*s %s s (empty crate %s s: the macro adds %.2f s)\n' \
    "$profile" $((19 - ${#profile})) "" "$one" "$none" "$extra"
done
echo
echo "load after: $(uptime | sed 's/.*load average: //')"
