#!/usr/bin/env python3
"""Prints criterion medians from target/criterion as markdown tables.

  criterion_medians.py                 the compile benchmark: phongc against naga, with ratios
  criterion_medians.py GROUP [GROUP…]  one column per group, one row per benchmark id
"""
import json
import pathlib
import sys

root = pathlib.Path(__file__).resolve().parents[2] / "target" / "criterion"

def median(*parts):
    path = root.joinpath(*parts, "new", "estimates.json")
    if not path.is_file():
        sys.exit(f"no {path}: run the benchmark first")
    return json.loads(path.read_text())["median"]["point_estimate"]

def ids(group):
    return sorted(p.name for p in (root / group).iterdir() if (p / "new").is_dir())

def unit(ns):
    return f"{ns / 1e6:.2f} ms" if ns >= 1e5 else f"{ns / 1e3:.1f} µs"

groups = sys.argv[1:]
if not groups:
    group = "text_to_three_targets"
    print("| shader | phongc (µs) | naga from WGSL (µs) | ratio |")
    print("|---|---:|---:|---:|")
    ratios = []
    for shader in ids(f"{group}/phongc"):
        ours, theirs = median(group, "phongc", shader), median(group, "naga_wgsl", shader)
        ratios.append(ours / theirs)
        print(f"| {shader} | {ours / 1e3:.1f} | {theirs / 1e3:.1f} | {ours / theirs:.2f}× |")
    ratios.sort()
    mid = len(ratios) // 2
    m = ratios[mid] if len(ratios) % 2 else (ratios[mid - 1] + ratios[mid]) / 2
    print(f"| **median ratio** | | | **{m:.2f}×** (worst {max(ratios):.2f}×) |")
else:
    print("| | " + " | ".join(groups) + " |")
    print("|---|" + "---:|" * len(groups))
    for name in ids(groups[0]):
        print(f"| {name} | " + " | ".join(unit(median(g, name)) for g in groups) + " |")
