#!/usr/bin/env bash
# Installs missing Debian packages, configures and builds Halogen into build/ (Release,
# warnings as errors). Shared by tools/run.sh and tools/test.sh so both use one build.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
"$root/tools/install-deps.sh"
build=${HALOGEN_BUILD_DIR:-$root/build}
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release -DHALOGEN_WERROR=ON >/dev/null
cmake --build "$build" --parallel "$(nproc)"
