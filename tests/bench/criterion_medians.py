#!/usr/bin/env python3
"""Prints the compile benchmark's medians as a markdown table, phongc against naga's path.

Run after `cargo bench -p phongc --bench compile`; reads target/criterion/.
"""
import json
import pathlib
import sys

root = pathlib.Path(__file__).resolve().parents[2] / "target" / "criterion" / "text_to_three_targets"
if not root.is_dir():
    sys.exit(f"no {root}: run `cargo bench -p phongc --bench compile` first")

def median_us(side, shader):
    estimates = json.loads((root / side / shader / "new" / "estimates.json").read_text())
    return estimates["median"]["point_estimate"] / 1000.0

shaders = sorted(p.name for p in (root / "phongc").iterdir() if (p / "new").is_dir())
print("| shader | phongc (µs) | naga from WGSL (µs) | ratio |")
print("|---|---:|---:|---:|")
ratios = []
for shader in shaders:
    ours, theirs = median_us("phongc", shader), median_us("naga_wgsl", shader)
    ratios.append(ours / theirs)
    print(f"| {shader} | {ours:.1f} | {theirs:.1f} | {ours / theirs:.2f}× |")
ratios.sort()
mid = len(ratios) // 2
median = ratios[mid] if len(ratios) % 2 else (ratios[mid - 1] + ratios[mid]) / 2
print(f"| **median ratio** | | | **{median:.2f}×** (worst {max(ratios):.2f}×) |")
