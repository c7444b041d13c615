#!/usr/bin/env bash
# The test command: installs what is missing (build, test and deploy groups: the container tests
# need podman), builds once (Release, -j2) and runs the whole suite with CTest.
# Usage: deploy/test.sh [extra ctest arguments]
set -euo pipefail
cd "$(dirname "$0")/.."
bash deploy/install-deps.sh build test deploy
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j2
ctest --test-dir build --output-on-failure -j2 "$@"
