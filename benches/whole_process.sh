#!/usr/bin/env bash
# Whole-process timing of `squeal` against the NumPy/SciPy peers (benches/peers/), issue 9.
#
#   benches/whole_process.sh            # 5 alternating runs of each command
#   RUNS=9 benches/whole_process.sh     # more runs
#   SQUEAL=path/to/squeal benches/whole_process.sh   # time that binary, build nothing
#
# Builds squeal in release, makes a virtual environment with numpy and scipy from PyPI
# (under the target directory; VENV=path to use another), writes the built-in brake with
# `squeal spec`, then times each job as a whole process (start-up, reading, assembly, solves,
# printing) pinned to one core with `taskset -c 0`, squeal and peer runs alternating so that
# drift on a shared machine hits both alike. Prints medians (wall clock, and CPU time, which
# other work on a shared machine disturbs less) and peer/squeal ratios; then squeal's sweep, map
# and propensity sampling (which has no peer here) on two cores (`taskset -c 0,1`) against one,
# in paired alternating runs; and the load average. Output goes to /dev/null.
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
TARGET="${CARGO_TARGET_DIR:-$ROOT/target}"
VENV="${VENV:-$TARGET/peers-venv}"
RUNS="${RUNS:-5}"
PEERS="$ROOT/benches/peers"

for tool in taskset python3 cargo; do
    command -v "$tool" >/dev/null || { echo "whole_process.sh: needs $tool" >&2; exit 2; }
done
# (before OMP_NUM_THREADS is set below: GNU nproc obeys it)
CORES="$(nproc)"
if [ "$CORES" -lt 2 ]; then
    echo "whole_process.sh: only one core: the two-core rows will equal the one-core ones" >&2
fi

if [ -z "${SQUEAL:-}" ]; then
    echo "building squeal (release)..." >&2
    (cd "$ROOT" && cargo build --release --quiet --bin squeal)
    SQUEAL="$TARGET/release/squeal"
fi

if ! "$VENV/bin/python" -c "import numpy, scipy" 2>/dev/null; then
    echo "making $VENV with numpy and scipy from PyPI..." >&2
    python3 -m venv "$VENV"
    "$VENV/bin/pip" install --quiet --disable-pip-version-check numpy scipy
fi
PY="$VENV/bin/python"
# LAPACK on one thread, like squeal pinned to one core (the peers also set this themselves).
export OPENBLAS_NUM_THREADS=1 OMP_NUM_THREADS=1 MKL_NUM_THREADS=1

WORK="$(mktemp -d)"
trap 'rm -rf "$WORK"' EXIT
SPEC="$WORK/brake.toml"
"$SQUEAL" spec >"$SPEC"

# Check first that the peer assembles the brake right (closed forms) and sees the same brake:
# the unstable frequencies of `analyze`.
"$PY" "$PEERS/selfcheck.py" "$SPEC" >"$WORK/selfcheck.txt" || { cat "$WORK/selfcheck.txt" >&2; exit 1; }
"$PY" "$PEERS/analyze.py" "$SPEC" >"$WORK/peer_analyze.txt"
"$SQUEAL" analyze -u >"$WORK/squeal_analyze.txt"
echo "peer analyze (unstable modes):" >&2
sed 's/^/  /' "$WORK/peer_analyze.txt" >&2

# CPU seconds (user + system) of the children in a saved `times` output (1 ms steps)
child_cpu() { awk 'NR == 2 { n = 0; for (i = 1; i <= 2; i++) { split($i, t, "m"); n += t[1] * 60 + t[2] } printf "%.3f\n", n }' "$1"; }

# seconds of one run of "$@": wall clock (bash's microsecond clock) and CPU (user + system of
# the run, from bash's `times` in this shell just before and after it), the CPU figure being
# less sensitive to other work on a shared machine
elapsed() {
    local t0 t1
    times >"$WORK/times0"
    t0=$EPOCHREALTIME
    "$@" >/dev/null
    t1=$EPOCHREALTIME
    times >"$WORK/times1"
    echo "$t1 - $t0 $(child_cpu "$WORK/times1") $(child_cpu "$WORK/times0")" |
        awk '{ printf "%.6f %.3f\n", $1 - $3, $4 - $5 }'
}

# median of column 1 (wall) or 2 (CPU)
median() { awk -v c="${1:-1}" '{ print $c }' | sort -g | awk '{ a[NR] = $1 } END { if (NR % 2) print a[(NR + 1) / 2]; else printf "%.6f\n", (a[NR / 2] + a[NR / 2 + 1]) / 2 }'; }

# job NAME -- SQUEAL_ARGS... -- PEER_SCRIPT: alternating one-core runs, then medians.
declare -A MED
job() {
    local name="$1"; shift
    local sargs=() peer
    shift # the first --
    while [ "$1" != "--" ]; do sargs+=("$1"); shift; done
    shift
    peer="$1"
    : >"$WORK/$name.squeal"
    : >"$WORK/$name.peer"
    # one warm-up of each (page cache, Python bytecode)
    elapsed taskset -c 0 "$SQUEAL" "${sargs[@]}" >/dev/null
    elapsed taskset -c 0 "$PY" "$PEERS/$peer" "$SPEC" >/dev/null
    for _ in $(seq "$RUNS"); do
        elapsed taskset -c 0 "$SQUEAL" "${sargs[@]}" >>"$WORK/$name.squeal"
        elapsed taskset -c 0 "$PY" "$PEERS/$peer" "$SPEC" >>"$WORK/$name.peer"
    done
    MED["$name.squeal"]=$(median <"$WORK/$name.squeal")
    MED["$name.peer"]=$(median <"$WORK/$name.peer")
    MED["$name.squeal.cpu"]=$(median 2 <"$WORK/$name.squeal")
    MED["$name.peer.cpu"]=$(median 2 <"$WORK/$name.peer")
}

# two copies of "$@" at once, one pinned to each core (the machine's own ceiling, below)
copies() {
    taskset -c 0 "$SQUEAL" "$@" >/dev/null &
    taskset -c 1 "$SQUEAL" "$@" >/dev/null
    wait
}

# two_cores NAME SQUEAL_ARGS...: squeal alone, one-core and two-core runs alternating (so that
# drift on a shared machine hits both alike), the one-core runs alternating between core 0 and
# core 1 (the cores of a shared VM need not run at the same speed): "two cores over one" is the
# ratio of these paired medians, not of runs made minutes apart. Alternating with them, two
# single-core copies at once, one per core: `2 T1 / T(copies)` is the throughput two cores give
# on independent work on this machine (1.6 to 1.7 rather than 2 when the VM's cores share the
# host's), the ceiling of any one process's two-core speed-up.
two_cores() {
    local name="$1"; shift
    : >"$WORK/$name.one"
    : >"$WORK/$name.two"
    : >"$WORK/$name.copies"
    local core=0
    for _ in $(seq "$RUNS"); do
        elapsed taskset -c "$core" "$SQUEAL" "$@" >>"$WORK/$name.one"
        elapsed taskset -c 0,1 "$SQUEAL" "$@" >>"$WORK/$name.two"
        elapsed copies "$@" >>"$WORK/$name.copies"
        core=$(( (core + 1) % 2 ))
    done
    MED["$name.one"]=$(median <"$WORK/$name.one")
    MED["$name.one.cpu"]=$(median 2 <"$WORK/$name.one")
    MED["$name.two"]=$(median <"$WORK/$name.two")
    MED["$name.two.cpu"]=$(median 2 <"$WORK/$name.two")
    MED["$name.copies"]=$(median <"$WORK/$name.copies")
}

echo "timing, $RUNS alternating runs each..." >&2
job analyze -- analyze -- analyze.py
job sweep -- sweep --steps 701 -- sweep.py
job naive -- sweep --steps 701 -- sweep_naive.py
job map -- map -- map.py
two_cores sweep sweep --steps 701
two_cores map map
# Propensity: 1,000 samples of the scatter in examples/cluster (each also runs the Sobol-index
# solves), on one core and on two.
PROPENSITY=(propensity --scatter "$ROOT/examples/cluster/scatter.toml" --samples 1000)
two_cores propensity "${PROPENSITY[@]}"

echo
echo "Whole process, median of $RUNS runs, one core (taskset -c 0); $CORES cores, $(uname -m)"
echo "$(grep -m1 'model name' /proc/cpuinfo 2>/dev/null | cut -d: -f2- | sed 's/^ //')"
echo "numpy $("$PY" -c 'import numpy; print(numpy.__version__)'), scipy $("$PY" -c 'import scipy; print(scipy.__version__)'), $("$PY" --version)"
echo
printf "%-28s %10s %10s %12s %12s   %s\n" "job" "squeal s" "peer s" "peer/squeal" "squeal 2c s" \
    "CPU s: squeal, peer, squeal 2c"
row() {
    local name="$1" label="$2" two="${3:-}"
    local s="${MED[$name.squeal]}" p="${MED[$name.peer]}"
    local t="-" tc="-"
    [ -n "$two" ] && t="$(printf "%.3f" "${MED[$two.two]}")" && tc="${MED[$two.two.cpu]}"
    printf "%-28s %10.3f %10.3f %12.2f %12s   %s, %s, %s\n" "$label" "$s" "$p" \
        "$(awk -v a="$p" -v b="$s" 'BEGIN { print a / b }')" "$t" \
        "${MED[$name.squeal.cpu]}" "${MED[$name.peer.cpu]}" "$tc"
}
row analyze "analyze / analyze.py"
row sweep "sweep 701 / sweep.py" sweep
row naive "sweep 701 / sweep_naive.py"
row map "map 15x9 / map.py" map
echo
echo "Two cores over one (squeal alone, paired runs: one core alternating 0 and 1, then 0,1),"
echo "and the machine's ceiling: two single-core copies at once, 2 T1 / T(copies):"
printf "%-26s %9s %10s %7s %12s %8s %9s   %s\n" "job" "1 core s" "2 cores s" "ratio" \
    "2 copies s" "ceiling" "of it" "CPU s: 1 core, 2 cores"
pair() {
    local name="$1" label="$2"
    local one="${MED[$name.one]}" two="${MED[$name.two]}" copies="${MED[$name.copies]}"
    awk -v l="$label" -v a="$one" -v b="$two" -v c="$copies" -v x="${MED[$name.one.cpu]}" \
        -v y="${MED[$name.two.cpu]}" 'BEGIN {
            r = a / b; k = 2 * a / c
            printf "%-26s %9.3f %10.3f %6.2fx %12.3f %7.2fx %8.0f%%   %s, %s\n", l, a, b, r, c, k, 100 * r / k, x, y
        }'
}
pair sweep "sweep --steps 701"
pair map "map 15x9"
pair propensity "propensity 1000 samples"
echo "load average at the end: $(cut -d' ' -f1-3 /proc/loadavg)"
