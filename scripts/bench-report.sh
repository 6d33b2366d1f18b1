#!/usr/bin/env bash
# Turn an ompl_grasp_benchmark log into an SQLite database and a PDF of plots (ompl_benchmark_statistics), then
# print a per-planner table: runs, success rate, median / p95 plan time, median breakdown, grasp quality and
# execution duration.
#
#   scripts/bench-report.sh FILE.log     -> FILE.db, FILE.pdf, table on stdout
#
# Times over all runs (an unsolved run counts with the time it used, i.e. about the time limit); breakdown,
# quality and execution over the solved runs. Needs ompl-demos (ompl_benchmark_statistics), /usr/bin/python3
# with sqlite3 (and matplotlib for the PDF).
set -euo pipefail
if [ $# -ne 1 ] || [ ! -f "$1" ]; then
  echo "usage: $0 FILE.log" >&2
  exit 2
fi
log="$1"
db="${log%.log}.db"
pdf="${db%.db}.pdf"
py=/usr/bin/python3
[ -x "$py" ] || py="$(command -v python3)"

stats="$(command -v ompl_benchmark_statistics.py || command -v ompl_benchmark_statistics || true)"
if [ -z "$stats" ]; then
  stats="$(find / -xdev \( -name ompl_benchmark_statistics.py -o -name ompl_benchmark_statistics \) -type f 2>/dev/null | head -n1 || true)"
fi
if [ -z "$stats" ]; then
  echo "bench-report: ompl_benchmark_statistics not found (install ompl-demos)" >&2
  exit 2
fi

rm -f "$db" "$pdf"
"$py" "$stats" "$log" -d "$db" -p >"${db%.db}.statistics.txt" 2>&1 || {
  cat "${db%.db}.statistics.txt" >&2
  echo "bench-report: ompl_benchmark_statistics failed on $log" >&2
  exit 1
}
rm -f "${db%.db}.statistics.txt"
echo "database: $db"
[ -f "$pdf" ] && echo "plots:    $pdf"

"$py" - "$db" <<'EOF'
import sqlite3
import statistics
import sys

db = sqlite3.connect(sys.argv[1])
cols = {r[1] for r in db.execute("PRAGMA table_info(runs)")}


def pct(values, p):
    """Nearest-rank percentile (p in 0..100) of a non-empty list."""
    v = sorted(values)
    k = max(0, min(len(v) - 1, int(-(-p * len(v) // 100)) - 1))
    return v[k]


def fmt(x, digits=4):
    return "-" if x is None else f"{x:.{digits}f}"


print(f"{'planner':<12} {'runs':>4} {'success':>8} {'median s':>9} {'p95 s':>9} {'rrt':>8} {'approach':>8} "
      f"{'scoring':>8} {'ik':>8} {'quality':>8} {'exec s':>7} {'exec/LB':>7}")
for pid, name in db.execute("SELECT id, name FROM plannerConfigs ORDER BY id"):
    rows = db.execute("SELECT * FROM runs WHERE plannerid = ?", (pid,))
    names = [d[0] for d in rows.description]
    runs = [dict(zip(names, r)) for r in rows.fetchall()]
    if not runs:
        continue
    ok = [r for r in runs if r.get("solved") and (r.get("grasp_valid", 1) in (1, None))]
    times = [r["time"] for r in runs if r.get("time") is not None]

    def med(key, rs=ok):
        v = [r[key] for r in rs if key in r and r[key] is not None]
        return statistics.median(v) if v else None

    ratio = [r["arm_motion_duration"] / r["execution_lower_bound"] for r in ok
             if r.get("arm_motion_duration") and r.get("execution_lower_bound")]
    label = name[len("geometric_"):] if name.startswith("geometric_") else name
    print(f"{label:<12} {len(runs):>4} {100.0 * len(ok) / len(runs):>7.1f}% "
          f"{fmt(statistics.median(times) if times else None):>9} {fmt(pct(times, 95) if times else None):>9} "
          f"{fmt(med('time_rrt')):>8} {fmt(med('time_approach')):>8} {fmt(med('time_scoring')):>8} "
          f"{fmt(med('time_ik')):>8} {fmt(med('grasp_quality')):>8} {fmt(med('execution_duration'), 2):>7} "
          f"{fmt(statistics.median(ratio) if ratio else None, 2):>7}")
EOF
