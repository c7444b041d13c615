#!/usr/bin/env bash
# The run command: installs what is missing (build group), builds Release and runs the main job.
set -euo pipefail
cd "$(dirname "$0")/.."
bash deploy/install-deps.sh build
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j2
exec build/bin/synergos-inspect "$@"
