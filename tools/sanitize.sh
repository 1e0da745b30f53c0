#!/usr/bin/env bash
# The sanitiser build: clang with AddressSanitizer and UndefinedBehaviorSanitizer in
# build-asan/, and the test suite under it on lavapipe with the validation layers on.
# Any sanitiser report fails the test it comes from (UBSan halts on its first error).
# usage: tools/sanitize.sh [ctest arguments, such as -R Hostile]
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
cd "$root"
bash tools/need-clang.sh
cmake -S . -B build-asan -G Ninja -DCMAKE_CXX_COMPILER=clang++ -DSLVK_SANITIZE=ON \
  -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
ninja -C build-asan -j2

icd=/usr/share/vulkan/icd.d/lvp_icd.x86_64.json
if [ -f "$icd" ]; then
  export VK_DRIVER_FILES="$icd" VK_ICD_FILENAMES="$icd"
  # lavapipe (Mesa 22.3.6-1+deb12u2) keeps an allocation that only its own static data
  # points to. The Vulkan loader unloads the driver when the instance is destroyed, and
  # LeakSanitizer then reports that block as a leak of no known module in every test
  # that made a device. Preloading the driver keeps it mapped until exit, so the block
  # stays reachable, as it is; leaks of slvk's own stay unreachable and are reported.
  lvp="$(sed -n 's/.*"library_path": *"\([^"]*\)".*/\1/p' "$icd")"
  [ -f "$lvp" ] && export LD_PRELOAD="$lvp${LD_PRELOAD:+:$LD_PRELOAD}"
fi
export SLVK_VALIDATION=1
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1"
# Leaks fail a test too (what the compiler interns stays reachable, so LSan is silent
# about it), except in slview: GLFW unloads the X libraries it opened before the leak
# check runs, and their own leaks (112 bytes, two callocs) are then of no known module.
if [ $# -gt 0 ]; then
  ASAN_OPTIONS="detect_leaks=1:abort_on_error=1" ctest --test-dir build-asan --output-on-failure -j2 "$@"
  exit
fi
status=0
ASAN_OPTIONS="detect_leaks=1:abort_on_error=1" ctest --test-dir build-asan --output-on-failure -j2 \
  -E '^Slview[.]' || status=1
ASAN_OPTIONS="detect_leaks=0:abort_on_error=1" ctest --test-dir build-asan --output-on-failure -j2 \
  -R '^Slview[.]' || status=1
exit $status
