#!/usr/bin/env bash
# Render, compare and build against object count: scenes of 1, 100, 1,000 and 10,000
# small spheres (sphere(8, 4), 48 triangles each) in a grid, with one variant (every
# object ruby Phong) or 40 (10 materials × 4 models). Median wall time and peak memory
# (/usr/bin/time) of RUNS runs of each command, at 512 × 512 on whatever Vulkan adapter
# wgpu finds (lavapipe where there is no GPU).
#
# Usage: tests/bench/objects.sh [RUNS]   (needs a release build: cargo build --release)
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
phongc=${PHONGC:-$root/target/release/phongc}
runs=${1:-5}
[ -x "$phongc" ] || { echo "no $phongc: run cargo build --release first" >&2; exit 1; }
[ -x /usr/bin/time ] || { echo "/usr/bin/time missing: apt-get install time" >&2; exit 1; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
export XDG_RUNTIME_DIR=${XDG_RUNTIME_DIR:-$work}

scene() { # scene N VARIANTS
  local n=$1 variants=$2
  python3 - "$n" "$variants" <<'PY'
import math, sys
n, variants = int(sys.argv[1]), int(sys.argv[2])
materials = ["ruby", "gold", "jade", "pearl", "emerald", "chrome", "brass", "bronze", "copper", "silver"]
models = ["phong", "gouraud", "blinn", "flat"]
side = math.ceil(math.sqrt(n))
print("scene many {")
print(f" camera {{ eye = (0, 0, {side * 1.3 + 2:g}); target = (0, 0, 0); fov = 45; far = 1000 }}")
print(" light sun { direction = (-1, -1, -1) }")
for i in range(n):
    x, y = (i % side - side / 2) * 1.2, (i // side - side / 2) * 1.2
    material = materials[i % 10] if variants > 1 else "ruby"
    model = models[(i // 10) % 4] if variants > 1 else "phong"
    print(f" object o{i} {{ mesh = sphere(8, 4); material = {material}; model = {model}; translate = ({x:.2f}, {y:.2f}, 0); scale = 0.5 }}")
print("}")
PY
}

median() { sort -n | awk '{ v[NR] = $1 } END { print (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2 }'; }

# measure LABEL COMMAND...: "| LABEL | median s | median MB |"
measure() {
  local label=$1; shift
  local seconds=() kilobytes=()
  for _ in $(seq "$runs"); do
    /usr/bin/time -f "%e %M" -o "$work/time" "$@" >/dev/null 2>&1 || true
    read -r s kb < "$work/time"
    seconds+=("$s"); kilobytes+=("$kb")
  done
  local s kb
  s=$(printf '%s\n' "${seconds[@]}" | median)
  kb=$(printf '%s\n' "${kilobytes[@]}" | median)
  printf '| %s | %.2f | %.0f |\n' "$label" "$s" "$(echo "$kb / 1024" | bc -l)"
}

echo "| command | median wall s | median peak MB |"
echo "|---|---|---|"
for variants in 1 40; do
  for n in 1 100 1000 10000; do
    scene "$n" "$variants" > "$work/n$n.phong"
    measure "render, $n objects, $variants variant(s)" "$phongc" render "$work/n$n.phong" -o "$work/out.png"
  done
done
for n in 1 100 1000 10000; do
  scene "$n" 40 > "$work/n$n.phong"
  measure "compare, $n objects, 40 variants" "$phongc" compare "$work/n$n.phong"
done
for n in 1 100 1000 10000; do
  scene "$n" 40 > "$work/n$n.phong"
  rm -rf "$work/build"
  measure "build, $n objects, 40 variants" "$phongc" build "$work/n$n.phong" -o "$work/build"
  echo "  ($(ls "$work/build" | wc -l) files)" >&2
done
