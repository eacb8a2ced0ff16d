#!/usr/bin/env bash
# The test command: installs what the tests need on Debian 12 (only what is missing),
# then fuzzes phongc for a bounded time and runs every test. One build profile serves
# the tests and every binary they run (BENCHMARKS.md, "CI").
set -euo pipefail
cd "$(dirname "$0")/.."

missing=()
command -v glslangValidator >/dev/null || missing+=(glslang-tools)
command -v spirv-val >/dev/null || missing+=(spirv-tools)
# The GPU cross-check runs on a real Vulkan driver: Mesa's lavapipe where there is no GPU.
dpkg -s mesa-vulkan-drivers >/dev/null 2>&1 || missing+=(mesa-vulkan-drivers)
dpkg -s libvulkan1 >/dev/null 2>&1 || missing+=(libvulkan1)
dpkg -s fonts-dejavu-core >/dev/null 2>&1 || missing+=(fonts-dejavu-core) # the bench plot's labels
# tests/browser.rs drives the authoring page in headless Chromium (WebGL2, WebGPU).
command -v chromium >/dev/null || missing+=(chromium)
# tests/opengl.rs draws the GLSL through a real OpenGL 3.3 context: Mesa's llvmpipe by EGL.
for package in libegl1 libegl-mesa0 libgl1-mesa-dri; do
  dpkg -s "$package" >/dev/null 2>&1 || missing+=("$package")
done
if ((${#missing[@]})); then
  echo "installing ${missing[*]}" >&2
  sudo=""
  [ "$(id -u)" -eq 0 ] || sudo=sudo
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

# Mesa warns without a runtime directory; any private (0700) directory will do.
if [ -z "${XDG_RUNTIME_DIR:-}" ]; then
  XDG_RUNTIME_DIR=$(mktemp -d)
  export XDG_RUNTIME_DIR
fi

# A bounded fuzzing run of every target (tests/fuzz), seeded with the shipped programs
# and, for the OBJ and MTL readers, the real-model corpus. cargo-fuzz uses nightly-only compiler
# flags; RUSTC_BOOTSTRAP lets the stable toolchain accept them. Without AddressSanitizer
# (`-s none`): phongc's own code on these paths is safe Rust, where an out-of-bounds access
# is a panic, which libFuzzer reports as a crash; the build is 30% shorter (BENCHMARKS.md, "CI"). Long runs,
# with it, are recorded in RELIABILITY.md.
command -v cargo-fuzz >/dev/null || cargo install cargo-fuzz --locked
RUSTC_BOOTSTRAP=1 cargo fuzz build --fuzz-dir tests/fuzz -O -s none
fuzz_corpus=$(mktemp -d)
# One target's bounded run, its output in the corpus directory's <target>.log.
fuzz() {
  local target=$1 seeds dict
  mkdir -p "$fuzz_corpus/$target"
  case $target in
    obj) seeds=(tests/corpus tests/data shaders/scenes) dict=tests/fuzz/obj.dict ;;
    mtl) seeds=(tests/corpus tests/data) dict=tests/fuzz/mtl.dict ;;
    *) seeds=(shaders/examples shaders/scenes tests/data) dict=tests/fuzz/phong.dict ;;
  esac
  RUSTC_BOOTSTRAP=1 cargo fuzz run --fuzz-dir tests/fuzz -O -s none "$target" "$fuzz_corpus/$target" \
    "${seeds[@]}" -- \
    -dict="$dict" -max_total_time="${PHONGC_FUZZ_SECONDS:-15}" -max_len=4096 -timeout=10 \
    >"$fuzz_corpus/$target.log" 2>&1
}
# libFuzzer runs on one core: two targets at a time.
fuzz_failed=()
for pair in "parse compile" "obj mtl"; do
  pids=()
  for target in $pair; do
    fuzz "$target" &
    pids+=($!)
  done
  set -- $pair
  wait "${pids[0]}" || fuzz_failed+=("$1")
  wait "${pids[1]}" || fuzz_failed+=("$2")
done
for target in parse compile obj mtl; do
  echo "fuzz $target:"
  tail -n 3 "$fuzz_corpus/$target.log"
done
for target in "${fuzz_failed[@]}"; do
  echo "fuzz target $target failed; the end of its log:" >&2
  tail -n 40 "$fuzz_corpus/$target.log" >&2
done
rm -rf "$fuzz_corpus"
if ((${#fuzz_failed[@]})); then
  exit 1
fi

cargo test --workspace --locked

# tint is in no registry: its test is #[ignore]d and run only where tint is installed.
if command -v tint >/dev/null; then
  # --workspace: the same features as the run above, so nothing is built again.
  cargo test --workspace --locked --test matrix -- --ignored tint
else
  echo "not run: tests/matrix.rs tint_accepts_every_wgsl_file (tint is not on PATH; no registry packages it)"
fi

# The facade without `model = auto` (what phongc-gpu and phongc-build users without it
# get). Its dependencies are the workspace build's (crates/phongc-workspace-hack lists
# the features a build of the facade alone would otherwise resolve apart).
cargo test --locked -p phongc --no-default-features --lib
