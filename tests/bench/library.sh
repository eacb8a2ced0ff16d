#!/usr/bin/env bash
# The whole library, end to end: the 24 built-in materials × 4 lit models (96 shaders),
# all three targets, in one `phongc build` run: wall time and peak memory. The baseline is
# what validating the same GLSL costs with glslangValidator invoked once per file.
#
# Usage: tests/bench/library.sh [RUNS]   (needs a release build: cargo build --release)
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
phongc=${PHONGC:-$root/target/release/phongc}
runs=${1:-7}
[ -x "$phongc" ] || { echo "no $phongc: run cargo build --release first" >&2; exit 1; }
command -v glslangValidator >/dev/null || { echo "glslangValidator missing: apt-get install glslang-tools" >&2; exit 1; }
[ -x /usr/bin/time ] || { echo "/usr/bin/time missing: apt-get install time" >&2; exit 1; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

names=$(sed -n 's/^material \([a-z_]*\) {$/\1/p' "$root/shaders/materials.phong")
for m in $names; do
  for model in flat gouraud phong blinn; do
    echo "shader ${m}_${model} { material = $m; model = $model; lights = [directional, point] }"
  done
done > "$work/library.phong"
count=$(grep -c '^shader' "$work/library.phong")

now() { date +%s%N; }
median() { sort -n | awk '{ v[NR] = $1 } END { print (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2 }'; }

build_ms=(); rss_kb=()
for _ in $(seq "$runs"); do
  rm -rf "$work/out"
  start=$(now)
  /usr/bin/time -f %M -o "$work/rss" "$phongc" build "$work/library.phong" -o "$work/out" 2>/dev/null
  build_ms+=($(( ($(now) - start) / 1000 )))
  rss_kb+=($(cat "$work/rss"))
done
files=$(ls "$work/out" | wc -l)
glsl=("$work"/out/*.vert "$work"/out/*.frag)

glslang_ms=()
for _ in $(seq "$runs"); do
  start=$(now)
  for f in "${glsl[@]}"; do glslangValidator "$f" >/dev/null; done
  glslang_ms+=($(( ($(now) - start) / 1000 )))
done

b=$(printf '%s\n' "${build_ms[@]}" | median)
g=$(printf '%s\n' "${glslang_ms[@]}" | median)
r=$(printf '%s\n' "${rss_kb[@]}" | median)
echo "| what | median of $runs | per shader |"
echo "|---|---|---|"
awk -v b="$b" -v g="$g" -v r="$r" -v n="$count" -v f="$files" -v k="${#glsl[@]}" 'BEGIN {
  printf "| phongc build: %d shaders → %d files (WGSL, GLSL 450, SPIR-V, manifest) | %.1f ms wall, %.1f MiB peak RSS | %.2f ms |\n", n, f, b / 1000, r / 1024, b / 1000 / n
  printf "| glslangValidator once per GLSL file (%d files) | %.1f ms wall | %.2f ms |\n", k, g / 1000, g / 1000 / n
  printf "| ratio phongc / glslangValidator | %.3f× | |\n", b / g
}'
