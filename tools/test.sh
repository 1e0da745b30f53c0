#!/usr/bin/env bash
# Quick start 2: build slvk and run the whole test suite on lavapipe with the
# Vulkan validation layers on.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/build.sh
# Force Mesa's CPU driver so results do not depend on the machine's GPU.
icd=/usr/share/vulkan/icd.d/lvp_icd.x86_64.json
[ -f "$icd" ] && export VK_DRIVER_FILES="$icd" VK_ICD_FILENAMES="$icd"
export SLVK_VALIDATION=1
ctest --test-dir build --output-on-failure -j2
