#!/usr/bin/env bash
# Quick start 1: build slvk and render the built-in teapot demo to slvk_demo.png.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/build.sh
./build/tools/slrender --demo -o slvk_demo.png --stats
echo "demo image: $(pwd)/slvk_demo.png"
