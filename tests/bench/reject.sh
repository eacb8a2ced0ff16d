#!/usr/bin/env bash
# How long `phongc check` takes on adversarial inputs of about 1 MB (goal: under a second
# each, valid or not). Prints a markdown table of the median of RUNS runs.
#
# Usage: tests/bench/reject.sh [RUNS]   (needs a release build: cargo build --release)
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
phongc=${PHONGC:-$root/target/release/phongc}
runs=${1:-5}
[ -x "$phongc" ] || { echo "no $phongc: run cargo build --release first" >&2; exit 1; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

python3 - "$work" <<'PY'
import sys
d = sys.argv[1]
cases = {
    "100k unknown properties in one block": "material m {\n" + "".join(f" p{i} = 1\n" for i in range(100000)) + "}\n",
    "50k valid materials": "".join(f"material m{i} {{ }}\n" for i in range(50000)),
    "20k shaders naming unknown materials": "".join(f"shader s{i} {{ material = nope{i}; model = phong }}\n" for i in range(20000)),
    "40k-deep inheritance chain": "material m0 { }\n" + "".join(f"material m{i+1} : m{i} {{ }}\n" for i in range(40000)),
    "one 1 MB name": "material " + "a" * 1000000 + " { }\n",
    "40k duplicate shaders": "shader s { model = phong }\n" * 40000,
    "one 1 MB line of errors": " ".join(f"material m{i} {{ diffuse = rgb(1, 2) }}" for i in range(30000)),
    "100k nested parentheses": "material m { shininess = " + "(" * 100000 + "1" + ")" * 100000 + " }",
    "unterminated comment": "material m { /* " + "x" * 1000000,
    "random bytes": "".join(chr(32 + (i * 7919) % 95) for i in range(1000000)),
}
for i, (name, text) in enumerate(cases.items()):
    with open(f"{d}/case{i}.phong", "w") as f:
        f.write(text)
    with open(f"{d}/case{i}.name", "w") as f:
        f.write(name)
PY

now() { date +%s%N; }
echo "| input (about 1 MB) | bytes | exit | median of $runs |"
echo "|---|---:|---:|---:|"
for file in "$work"/case*.phong; do
  name=$(cat "${file%.phong}.name")
  times=()
  for _ in $(seq "$runs"); do
    start=$(now)
    set +e; "$phongc" check "$file" >/dev/null 2>&1; rc=$?; set -e
    times+=($(( ($(now) - start) / 1000 )))
  done
  median=$(printf '%s\n' "${times[@]}" | sort -n | awk '{ v[NR] = $1 } END { print v[int((NR + 1) / 2)] }')
  awk -v n="$name" -v b="$(stat -c %s "$file")" -v r="$rc" -v m="$median" \
    'BEGIN { printf "| %s | %d | %d | %.1f ms |\n", n, b, r, m / 1000 }'
done
