#!/usr/bin/env bash
# Installs every Debian 12 package Halogen's build, tests, benchmarks and sandbox need.
# Idempotent: checks first and does nothing when everything is present. Run as root (or with sudo).
set -euo pipefail

packages=(
  # toolchain
  build-essential cmake pkg-config git
  # Vulkan: loader + headers, lavapipe, validation layers, shader compiler, vulkaninfo
  libvulkan-dev mesa-vulkan-drivers vulkan-validationlayers glslang-tools vulkan-tools
  # maths, windowing, assets, images
  libglm-dev libglfw3-dev libtinygltf-dev nlohmann-json3-dev libstb-dev libopenimageio-dev
  openimageio-tools  # idiff/oiiotool, handy for inspecting goldens and diffs
  libmeshoptimizer-dev libimgui-dev
  # BC3 (S3TC5) compression of the lightmaps (render/data lightmap_texture)
  libsquish-dev
  # CPU ray tracing: ground truth and baking (bake/)
  libembree-dev
  # engine: scripting, fibers, hashing, CLI, queues
  liblua5.4-dev libboost-context-dev libxxhash-dev libcli11-dev libconcurrentqueue-dev
  # tests, benchmarks, plots, window tests
  googletest libgtest-dev libgmock-dev libbenchmark-dev python3-matplotlib xvfb xauth
  # a window manager inside Xvfb, so the window tests can minimise (tests/render/with_window_manager.sh)
  openbox
  # the sanitizer and fuzzing build (tools/sanitize.sh): clang with libFuzzer
  clang-14 libfuzzer-14-dev
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

# Node.js runs the Khronos glTF-Validator, the oracle of the differential glTF test
# (tests/render/gltf_oracle.py). Checked by command: a machine may have Node.js from elsewhere.
if ! command -v node >/dev/null || ! command -v npm >/dev/null; then
  missing+=(nodejs npm)
fi

# The validator itself, from the npm registry, pinned by tools/gltf-validator/package-lock.json.
install_validator() {
  local dir
  dir=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)/gltf-validator
  if [ ! -f "$dir/node_modules/gltf-validator/package.json" ]; then
    echo "install-deps: npm ci in tools/gltf-validator"
    (cd "$dir" && npm ci --no-audit --no-fund --loglevel=error)
  fi
}

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  install_validator
  exit 0
fi

echo "install-deps: installing ${#missing[@]} missing packages: ${missing[*]}"
SUDO=""
if [ "$(id -u)" -ne 0 ]; then
  command -v sudo >/dev/null || { echo "install-deps: need root (or sudo) to install: ${missing[*]}" >&2; exit 1; }
  SUDO=sudo
fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
install_validator
echo "install-deps: done"
