#!/usr/bin/env bash
# The test command: installs what the tests need on Debian 12 (only what is missing),
# then builds phongc (debug and release: the tests compare their outputs) and runs every test.
set -euo pipefail
cd "$(dirname "$0")/.."

missing=()
command -v glslangValidator >/dev/null || missing+=(glslang-tools)
command -v spirv-val >/dev/null || missing+=(spirv-tools)
if ((${#missing[@]})); then
  echo "installing ${missing[*]}" >&2
  sudo=""
  [ "$(id -u)" -eq 0 ] || sudo=sudo
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

cargo build --release --locked
cargo test --workspace --locked
