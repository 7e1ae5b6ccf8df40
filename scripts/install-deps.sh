#!/usr/bin/env bash
# Installs the Debian 12 packages pemrender builds, runs and tests with. Idempotent:
# does nothing when every package is present.
set -euo pipefail

packages=(
  build-essential cmake pkg-config
  # The test build (the `check` preset): clang with its sanitizer and libFuzzer runtimes.
  clang clang-14 libclang-rt-14-dev libfuzzer-14-dev
  libvulkan-dev mesa-vulkan-drivers vulkan-validationlayers
  glslang-tools glslang-dev spirv-tools
  libglm-dev libtinygltf-dev libopenimageio-dev
  libcpp-httplib-dev nlohmann-json3-dev libgtest-dev libembree-dev libcli11-dev zlib1g-dev
  python3-matplotlib prometheus nginx wrk
  # The page's browser tests (tests/web): playwright-core drives this chromium, headless;
  # the font gives its screenshots text without recommends.
  chromium fonts-dejavu-core
)
# The tests' npm tools (scripts/install-test-tools.sh) need npm; a Node.js installed
# otherwise (with its own npm) is kept.
if ! command -v npm >/dev/null; then
  packages+=(nodejs npm)
fi

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed'; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi

if [ "$(id -u)" -ne 0 ]; then
  echo "pemrender: missing Debian packages: ${missing[*]}" >&2
  echo "pemrender: run as root (or: sudo apt-get install ${missing[*]})" >&2
  exit 1
fi

echo "pemrender: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
apt-get update -q
# nginx and prometheus are tools here (the tests start their own, on loopback): their
# packages must not start system daemons listening on every address.
policy=/usr/sbin/policy-rc.d
if [ ! -e "$policy" ]; then
  printf '#!/bin/sh\nexit 101\n' > "$policy"
  chmod +x "$policy"
  trap 'rm -f "$policy"' EXIT
fi
apt-get install -y -q --no-install-recommends "${missing[@]}"
