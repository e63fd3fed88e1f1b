#!/usr/bin/env python3
"""Medians and target ratios of the last criterion run (the numbers BENCHMARKS.md quotes).

    python3 benches/summary.py      # reads $CARGO_TARGET_DIR/criterion or target/criterion
"""
import glob
import json
import os
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
base = os.environ.get("CRITERION_HOME") or os.path.join(
    os.environ.get("CARGO_TARGET_DIR", os.path.join(ROOT, "target")), "criterion"
)

med = {}
for path in glob.glob(os.path.join(base, "**", "new", "estimates.json"), recursive=True):
    bench = json.load(open(os.path.join(os.path.dirname(path), "benchmark.json")))
    with open(path) as f:
        med[bench["full_id"]] = json.load(f)["median"]["point_estimate"]
if not med:
    sys.exit(f"no criterion results under {base}")


def fmt(ns):
    if ns >= 1e9:
        return f"{ns / 1e9:.3f} s"
    if ns >= 1e6:
        return f"{ns / 1e6:.3f} ms"
    if ns >= 1e3:
        return f"{ns / 1e3:.2f} µs"
    return f"{ns:.0f} ns"


print("| benchmark | median |\n| --- | ---: |")
for k in sorted(med):
    print(f"| `{k}` | {fmt(med[k])} |")


def ratio(label, a, b, target=None):
    if a in med and b in med:
        r = med[a] / med[b]
        t = f" (target {target})" if target else ""
        print(f"- {label}: {r:.2f}{t}")


print("\nRatios (this run):")
A = "assembly66/"
ratio("quadrature assembly / generated", A + "runtime_quadrature", A + "generated", ">= 50")
ratio("from-scratch runtime / generated", A + "runtime_from_scratch", A + "generated")
ratio("cached runtime / generated", A + "runtime_cached", A + "generated", ">= 3")
ratio("generated / copy floor (SMatrix)", A + "generated", A + "copy_floor_smatrix", "<= 3")
ratio("runtime reassemble / generated", A + "runtime_cached_parts", A + "generated")
E = "eigen66/"
ratio("modes_right / bare faer right", E + "modes_right", E + "faer_std_right")
ratio("generalized right / standard right", E + "faer_gen_right", E + "faer_std_right")
ratio("modes_right / modes_values", E + "modes_right", E + "modes_values")
ratio("faer values / nalgebra values", E + "faer_std_values", E + "nalgebra_values")
for road in ("generated", "runtime"):
    S = f"sweep701_{road}/"
    threads = [k for k in med if k.startswith(S) and k.endswith("_threads")]
    for t in threads:
        ratio(f"sweep {road}: 1 thread / {t[len(S):]}", S + "1_thread", t, ">= 1.7 on 2 cores")
