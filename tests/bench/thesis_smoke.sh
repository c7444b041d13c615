#!/usr/bin/env bash
# Smoke check of the thesis-experiment harness (docs/experiments.md): one run per configuration of
# Table 4.8, Table 5.3, Table 4.4 (Pouring) and Table 4.2 on the real LEGO recordings with short caps, then Debian's ompl_benchmark_statistics must turn every log into its
# SQLite database with one row per run. Usage: thesis_smoke.sh SYNERGOS_BENCH ROBOTS_DIR OUT_DIR
set -euo pipefail
bench="$1"
robots="$2"
out="$3"
stats="$(command -v ompl_benchmark_statistics || true)"
if [ -z "$stats" ]; then
  echo "ompl_benchmark_statistics not installed (Debian package ompl-demos): skipped"
  exit 77
fi
rm -rf "$out"
mkdir -p "$out"
"$bench" thesis --smoke --runs 1 --only table4_8,table5_3,table4_2_recorded,table4_4 --robots "$robots" --out "$out" > "$out/bench.txt"
logs=("$out"/table4_8_*.log "$out"/table5_3.log "$out"/table4_2_recorded.log "$out"/table4_4.log)
[ "${#logs[@]}" -eq 7 ] || { echo "expected 7 logs, got ${#logs[@]}"; exit 1; }
grep -q "^## Table 4.8 a)" "$out/report.md" || { echo "report.md lacks the Table 4.8 section"; exit 1; }
grep -q "^## Table 5.3" "$out/report.md" || { echo "report.md lacks the Table 5.3 section"; exit 1; }
grep -q "^## Table 4.2 — real LEGO" "$out/report.md" || { echo "report.md lacks the recorded Table 4.2 section"; exit 1; }
grep -q "^### Table 4.4: L" "$out/report.md" || { echo "report.md lacks the Table 4.4 likeness table"; exit 1; }
grep -q "^## Fig 4.5" "$out/report.md" || { echo "report.md lacks the Fig 4.5 section"; exit 1; }
[ -s "$out/fig4_5.fig.json" ] || { echo "fig4_5.fig.json missing"; exit 1; }
/usr/bin/python3 "$stats" -d "$out/benchmark.db" "${logs[@]}" > "$out/stats.txt"
/usr/bin/python3 - "$out/benchmark.db" <<'PY'
import sqlite3, sys
db = sqlite3.connect(sys.argv[1])
experiments = db.execute("SELECT COUNT(*) FROM experiments").fetchone()[0]
configs = db.execute("SELECT COUNT(*) FROM plannerConfigs").fetchone()[0]
runs = db.execute("SELECT COUNT(*) FROM runs").fetchone()[0]
timed = db.execute("SELECT COUNT(*) FROM runs WHERE time IS NOT NULL AND solved IS NOT NULL").fetchone()[0]
print(f"experiments {experiments}, planner configurations {configs}, runs {runs}")
# Table 4.8: 4 experiments x 3 configurations; Table 5.3 and the recorded Table 4.2: 1 experiment
# x 4 configurations each; Table 4.4: 1 experiment x 2 configurations, (a) one run, (d) one run only
# after a solved (a).
assert experiments == 7, experiments
assert configs == 13, configs
assert runs in (21, 22) and timed == runs, (runs, timed)
PY
# The figure data of Table 5.3 is JSON; its Fig 5.9 snapshots (when (a) and (b) both solved a run)
# hold every listed link in each snapshot, and the link tree's parents are listed links.
/usr/bin/python3 - "$out/table5_3.fig.json" <<'PY'
import json, sys
data = json.load(open(sys.argv[1]))
assert len(data["planners"]) == 4, len(data["planners"])
fig = data.get("fig5_9")
if fig is not None:
    links = fig["links"]
    assert all(-1 <= l["parent"] < len(links) for l in links)
    assert len(fig["planners"]) == 2
    for p in fig["planners"]:
        assert len(p["snapshots"]) == 6 and all(len(s) == len(links) for s in p["snapshots"])
    assert any(s["type"] == "cylinder" for s in fig["scene"]) and any(s["type"] == "box" for s in fig["scene"])
print("table5_3.fig.json:", "Fig 5.9 snapshots" if fig is not None else "no run solved by both (a) and (b)")
PY
