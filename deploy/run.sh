#!/usr/bin/env bash
# The run command: installs what is missing (build group), builds Release, then runs the main job:
# synergosd on the embedded MADAR model and the default synergy models, answering a demonstration
# plan sent by the `synergos` CLI. Usage: deploy/run.sh [extra `synergos plan` flags]
set -euo pipefail
cd "$(dirname "$0")/.."
bash deploy/install-deps.sh build
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j2

state_dir=$(mktemp -d)
trap 'kill "${server_pid:-}" 2>/dev/null || true; wait "${server_pid:-}" 2>/dev/null || true; rm -rf "$state_dir"' EXIT
# A private copy of the shipped models, so learning or replacing models here never touches robots/.
cp -r robots/madar/models "$state_dir/models"
build/bin/synergosd --listen 127.0.0.1:0 --port-file "$state_dir/port" --models-dir "$state_dir/models" \
  >"$state_dir/synergosd.log" 2>&1 &
server_pid=$!
for _ in $(seq 1 200); do
  [ -s "$state_dir/port" ] && break
  kill -0 "$server_pid" 2>/dev/null || { cat "$state_dir/synergosd.log"; exit 1; }
  sleep 0.05
done
server="127.0.0.1:$(cat "$state_dir/port")"
echo "synergosd is serving on $server (log: synergosd.log)"
build/bin/synergos --server "$server" health
build/bin/synergos --server "$server" models list
echo
echo "Demonstration plan: both arms from 'home' to 'ready' with ZOS-RRTConnect in the box of the"
echo "Free-movement synergies (thesis Section 4.2), 4 racing planner instances (--no-direct: the"
echo "straight motion in B_k is free here, and would otherwise be the answer without a race)"
build/bin/synergos --server "$server" plan --group arms --start home --goal ready --planner zos_rrtconnect \
  --model free_movement --time 1 --instances 4 --seed 7 --no-direct --no-progress "$@"
