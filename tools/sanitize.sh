#!/usr/bin/env bash
# The sanitizer and fuzzing part of tools/test.sh (docs/SECURITY.md, "Sanitizers and fuzzing"):
#  1. build-asan (clang-14, ASan + UBSan, libFuzzer coverage): the CPU-side suites (jobs, ECS,
#     scripts, hostile glTF, the sandbox game and its level loading and hot reload without
#     rendering) run under the sanitizers, then
#     every fuzzer for HALOGEN_FUZZ_SECONDS (default 60) and its regression inputs (label fuzz);
#  2. build-tsan (TSan with fiber annotations, as docs/spu_jobs.md gives it): the spu_jobs suites.
# HALOGEN_SANITIZERS=0 skips all of it (for quick local runs; CI runs it).
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
if [ "${HALOGEN_SANITIZERS:-1}" = 0 ]; then
  echo "sanitize: skipped (HALOGEN_SANITIZERS=0)"
  exit 0
fi
jobs=$(nproc)
asan=${HALOGEN_ASAN_BUILD_DIR:-$root/build-asan}
tsan=${HALOGEN_TSAN_BUILD_DIR:-$root/build-tsan}
start=$(date +%s)

CC=clang-14 CXX=clang++-14 cmake -S "$root" -B "$asan" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DHALOGEN_SANITIZE=address,undefined -DHALOGEN_FUZZ=ON -DHALOGEN_BUILD_BENCH=OFF \
  -Dfuzz_seconds="${HALOGEN_FUZZ_SECONDS:-60}" >/dev/null
suites=(spu_jobs_tests halogen_ecs_tests scripts_tests gltf_hostile_tests sandbox_tests sandbox_level_tests)
cmake --build "$asan" --parallel "$jobs" --target "${suites[@]}" gltf_fuzz scene_fuzz replay_fuzz lua_fuzz
# Lavapipe (dlopen'ed by the loader) leaks a few bytes LeakSanitizer cannot attribute; the
# CPU suites here never create a device, so leak checking stays on.
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
export ASAN_OPTIONS=detect_stack_use_after_return=0
for s in "${suites[@]}"; do
  exe=$(find "$asan/tests" -type f -name "$s" -perm -u+x | head -1)
  echo "sanitize: ASan+UBSan $s"
  "$exe" --gtest_brief=1
done
ctest --test-dir "$asan" --output-on-failure -L fuzz
echo "sanitize: ASan+UBSan and fuzzing took $(( $(date +%s) - start )) s"

t0=$(date +%s)
cmake -S "$root" -B "$tsan" -DHALOGEN_SANITIZE=thread -DCMAKE_BUILD_TYPE=RelWithDebInfo -DHALOGEN_BUILD_BENCH=OFF >/dev/null
cmake --build "$tsan" --parallel "$jobs" --target spu_jobs_tests spu_jobs_alloc_tests
ctest --test-dir "$tsan" --output-on-failure -R '^spu_jobs\.'
echo "sanitize: TSan spu_jobs took $(( $(date +%s) - t0 )) s; all sanitizer steps $(( $(date +%s) - start )) s"
