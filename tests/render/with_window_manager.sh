#!/usr/bin/env bash
# Runs a command on the current display (ctest runs this inside xvfb-run) with openbox managing
# it: a bare Xvfb has no window manager, so a request to minimise (glfwIconifyWindow, an ICCCM
# WM_CHANGE_STATE message) would go unanswered. Sets HALOGEN_WINDOW_MANAGER=openbox, which makes
# the window tests (tests/render/window_test.cpp) require that minimising really happens.
# Fails, naming the package, if openbox is missing (tools/install-deps.sh installs it).
# Usage: with_window_manager.sh COMMAND [ARGS...]
set -euo pipefail
if ! command -v openbox >/dev/null; then
  echo "with_window_manager.sh: openbox is not installed; the window tests need a window manager to minimise" \
       "(Debian package openbox, installed by tools/install-deps.sh)" >&2
  exit 1
fi
ready=$(mktemp -u "${TMPDIR:-/tmp}/halogen_wm_ready.XXXXXX")
# --startup runs once openbox manages the screen; only then are iconify requests answered.
openbox --sm-disable --startup "touch $ready" >/dev/null 2>&1 &
wm=$!
for _ in $(seq 100); do
  [ -e "$ready" ] && break
  kill -0 "$wm" 2>/dev/null || { echo "with_window_manager.sh: openbox exited at start" >&2; exit 1; }
  sleep 0.1
done
if [ ! -e "$ready" ]; then
  echo "with_window_manager.sh: openbox did not start managing the display within 10 s" >&2
  kill "$wm" 2>/dev/null || true
  exit 1
fi
rm -f "$ready"
status=0
HALOGEN_WINDOW_MANAGER=openbox "$@" || status=$?
kill "$wm" 2>/dev/null || true
wait "$wm" 2>/dev/null || true
exit "$status"
