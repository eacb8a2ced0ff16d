#!/usr/bin/env bash
# `phongc build` of a library of N distinct shaders to every target (WGSL, GLSL, SPIR-V,
# MSL, HLSL): per-shader wall time and peak RSS, for each N given (issue 15's goals:
# ≤ 0.3 ms per shader on 2 cores, peak RSS flat and ≤ 64 MB from 500 to 10,000 shaders).
# Every shader has its own baked material (a distinct diffuse colour), so N shaders are N
# variants; models, light sets and viewers rotate through 48 combinations.
#
# Usage: [TARGETS=wgsl,glsl,spirv] tests/bench/scale_build.sh [N ...] (default 500 2000 10000;
# needs cargo build --release)
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
phongc=${PHONGC:-$root/target/release/phongc}
[ -x "$phongc" ] || { echo "no $phongc: run cargo build --release first" >&2; exit 1; }
[ -x /usr/bin/time ] || { echo "/usr/bin/time missing: apt-get install time" >&2; exit 1; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
sizes=("$@")
[ ${#sizes[@]} -gt 0 ] || sizes=(500 2000 10000)

library() {
  python3 - "$1" <<'PY'
import sys
n = int(sys.argv[1])
models = ["flat", "gouraud", "phong", "blinn"]
lights = ["[directional]", "[point]", "[directional, point]", "[point, point, directional]"]
viewers = ["local", "infinite"]
forms = ["reflect", "halfway"]
combos = [(m, l, v, f) for m in models for l in lights for v in viewers for f in forms][:48]
for i in range(n):
    m, l, v, f = combos[i % len(combos)]
    r, g = (i % 97) / 97, (i // 97 % 89) / 89
    print(f"material m{i} : ruby {{ diffuse = rgb({r:.4f}, {g:.4f}, 0.3) }}")
    print(f"shader s{i} {{ material = m{i}; model = {m}; lights = {l}; viewer = {v}; specular = {f} }}")
PY
}

echo "| shaders | files | wall s | ms per shader | peak RSS MB |"
echo "|---|---|---|---|---|"
for n in "${sizes[@]}"; do
  library "$n" > "$work/lib$n.phong"
  rm -rf "$work/out"
  start=$(date +%s%N)
  /usr/bin/time -f %M -o "$work/rss" "$phongc" build "$work/lib$n.phong" -o "$work/out" \
    -t "${TARGETS:-wgsl,glsl,spirv,msl,hlsl}" 2>/dev/null
  ms=$(( ($(date +%s%N) - start) / 1000000 ))
  files=$(ls "$work/out" | wc -l)
  awk -v n="$n" -v f="$files" -v ms="$ms" -v kb="$(cat "$work/rss")" \
    'BEGIN { printf "| %d | %d | %.2f | %.3f | %.1f |\n", n, f, ms / 1000, ms / n, kb / 1024 }'
done
