#!/usr/bin/env bash
# The test command: installs what the tests need on Debian 12 (only what is missing),
# then builds phongc (debug and release: the tests compare their outputs) and runs every test.
set -euo pipefail
cd "$(dirname "$0")/.."

missing=()
command -v glslangValidator >/dev/null || missing+=(glslang-tools)
command -v spirv-val >/dev/null || missing+=(spirv-tools)
# The GPU cross-check runs on a real Vulkan driver: Mesa's lavapipe where there is no GPU.
dpkg -s mesa-vulkan-drivers >/dev/null 2>&1 || missing+=(mesa-vulkan-drivers)
dpkg -s libvulkan1 >/dev/null 2>&1 || missing+=(libvulkan1)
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

cargo build --release --locked
cargo test --workspace --locked
