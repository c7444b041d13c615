#!/usr/bin/env bash
# The shipped task of the real LEGO recordings derives from the shared data: synergos-recorded-task
# maps one of its recordings again and must write exactly the query the task file ships for it.
# Skipped (exit 77) when the shared data is absent. Usage:
#   recorded_task_check.sh SYNERGOS_RECORDED_TASK ROBOTS_DIR DATA_DIR OUT_DIR
set -euo pipefail
tool="$1"
robots="$2"
data="$3"
out="$4"
source="human_assembly/Task4/Human1/trial1.txt"
mkdir -p "$out"
set +e
"$tool" --robots-dir "$robots" --data-dir "$data" --source "$source" --out "$out/one.json" --jobs 1
status=$?
set -e
if [ "$status" -eq 77 ]; then
  echo "skipped: the shared recordings are absent (the task file ships without them)"
  exit 77
fi
[ "$status" -eq 0 ] || { echo "synergos-recorded-task exited with $status"; exit 1; }
/usr/bin/python3 - "$out/one.json" "$robots/madar/tasks/lego_assembly_recorded.json" "$source" <<'PY'
import json, sys
written = json.load(open(sys.argv[1]))["recordings"]["queries"]
shipped = [q for q in json.load(open(sys.argv[2]))["recordings"]["queries"] if q["source"] == sys.argv[3]]
assert len(written) == 1, written
assert len(shipped) == 1, "the task file has no query of " + sys.argv[3]
assert written == shipped, (written, shipped)
print("the shipped query of", sys.argv[3], "is reproduced from the recording")
PY
