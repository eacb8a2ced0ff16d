#!/usr/bin/env bash
# The test command: installs what the tests need on Debian 12 (only what is missing),
# then builds phongc (debug and release: the tests compare their outputs), fuzzes it for
# a bounded time and runs every test.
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

# The release binary (target/release), the fuzz targets (tests/fuzz/target) and the
# workspace's tests (target/debug) build in directories of their own, so they build at
# once: on a machine of few cores each fills the gaps the others leave (a crate chain
# waiting on one crate, a link, the fuzzers' one thread). Each background job's output is
# kept and printed when it is waited for; a failed job fails the run.
logs=$(mktemp -d)
jobs_started=()
trap 'for pid in "${jobs_started[@]}"; do kill "$pid" 2>/dev/null || true; done; rm -rf "$logs"' EXIT
start() { # start NAME COMMAND...: runs COMMAND in the background, its output in $logs/NAME
  local name=$1
  shift
  "$@" >"$logs/$name" 2>&1 &
  jobs_started+=($!)
  eval "job_$name=$!"
}
finish() { # finish NAME: waits for the job, prints its output, fails the run if it failed
  local pid_var="job_$1"
  if wait "${!pid_var}"; then
    cat "$logs/$1"
  else
    cat "$logs/$1" >&2
    echo "failed: $1" >&2
    exit 1
  fi
}

# Only the binary: the CLI test compares its output with the debug build's.
start release cargo build --release --locked -p phongc-cli --bin phongc

# A bounded fuzzing run of every target (tests/fuzz), seeded with the shipped programs
# and, for the OBJ and MTL readers, the real-model corpus. cargo-fuzz uses nightly-only
# compiler flags; RUSTC_BOOTSTRAP lets the stable toolchain accept them. Long runs are
# recorded in RELIABILITY.md.
command -v cargo-fuzz >/dev/null || cargo install cargo-fuzz --locked
fuzz_all() {
  local corpus target
  corpus=$(mktemp -d)
  for target in parse compile obj mtl; do
    mkdir -p "$corpus/$target"
    case $target in
      obj) seeds=(tests/corpus tests/data shaders/scenes) dict=tests/fuzz/obj.dict ;;
      mtl) seeds=(tests/corpus tests/data) dict=tests/fuzz/mtl.dict ;;
      *) seeds=(shaders/examples shaders/scenes tests/data) dict=tests/fuzz/phong.dict ;;
    esac
    echo "fuzz $target:"
    RUSTC_BOOTSTRAP=1 cargo fuzz run --fuzz-dir tests/fuzz -O "$target" "$corpus/$target" \
      "${seeds[@]}" -- \
      -dict="$dict" -max_total_time="${PHONGC_FUZZ_SECONDS:-15}" -max_len=4096 -timeout=10 \
      2>&1 | tail -n 3
  done
  rm -rf "$corpus"
}
start fuzz fuzz_all

cargo test --workspace --locked --no-run
finish release

# The facade without `model = auto` (what phongc-gpu and phongc-build users without it
# get) builds while the suites run: cargo holds target/debug only while it builds. Its
# dependencies build with other features, so it is run last.
start no_auto cargo test --locked -p phongc --no-default-features --lib --no-run

cargo test --workspace --locked

# tint is in no registry: its test is #[ignore]d and run only where tint is installed.
if command -v tint >/dev/null; then
  # --workspace: the same features as the run above, so nothing is built again.
  cargo test --workspace --locked --test matrix -- --ignored tint
else
  echo "not run: tests/matrix.rs tint_accepts_every_wgsl_file (tint is not on PATH; no registry packages it)"
fi

finish fuzz
finish no_auto
cargo test --locked -p phongc --no-default-features --lib
