#!/usr/bin/env bash
# README's main command: install what is missing, configure, build, then run the sandbox.
# Extra arguments go to the sandbox (see `build/sandbox/halogen_sandbox --help`).
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
"$root/tools/build.sh"
build=${HALOGEN_BUILD_DIR:-$root/build}
exec "$build/sandbox/halogen_sandbox" "$@"
