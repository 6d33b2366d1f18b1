#!/usr/bin/env bash
# Turn an ompl_grasp_benchmark log into an SQLite database and a PDF of plots (ompl_benchmark_statistics), print
# a per-planner table: runs, success rate, median / p95 plan time, median breakdown, grasp quality, execution
# duration, median solve() time (time_solve, when the log has it) (and the physics pass rate of a --validate-physics log), and draw a summary PNG: success rate bars,
# plan time box plot (log axis, median labelled), median breakdown bars (time_rrt, time_approach, time_scoring,
# time_ik; grouped on a log axis, the sum labelled).
#
#   scripts/bench-report.sh FILE.log     -> FILE.db, FILE.pdf, FILE.png, table on stdout
#   scripts/bench-report.sh FILE.db      the same from a database (e.g. the sweep.db of python3 -m ompl_grasp.sweep,
#                                        docs/PYTHON.md): FILE.pdf, FILE.png, table; the database is kept
#
# Times over all runs (an unsolved run counts with the time it used, i.e. about the time limit); breakdown,
# quality and execution over the solved runs. Needs ompl-demos (ompl_benchmark_statistics), /usr/bin/python3
# with sqlite3 and matplotlib (python3-matplotlib: the PDF and the PNG).
set -euo pipefail
if [ $# -ne 1 ] || [ ! -f "$1" ]; then
  echo "usage: $0 FILE.log" >&2
  exit 2
fi
log="$1"
db="${log%.log}.db"
from_db=0
case "$log" in *.db) db="$log"; from_db=1 ;; esac
pdf="${db%.db}.pdf"
png="${db%.db}.png"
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

if [ "$from_db" -eq 1 ]; then
  rm -f "$pdf" "$png"
  stats_input=()
else
  rm -f "$db" "$pdf" "$png"
  stats_input=("$log")
fi
"$py" "$stats" "${stats_input[@]}" -d "$db" -p >"${db%.db}.statistics.txt" 2>&1 || {
  cat "${db%.db}.statistics.txt" >&2
  echo "bench-report: ompl_benchmark_statistics failed on $log" >&2
  exit 1
}
rm -f "${db%.db}.statistics.txt"
echo "database: $db"
[ -f "$pdf" ] && echo "plots:    $pdf"

# the table on stdout, then the summary PNG, both from the database
"$py" - "$db" "$png" <<'EOF'
import sqlite3
import statistics
import sys

db = sqlite3.connect(sys.argv[1])
cols = {r[1] for r in db.execute("PRAGMA table_info(runs)")}
physics = "physics_pass" in cols
parts = [("time_rrt", "RRT"), ("time_approach", "approach"), ("time_scoring", "scoring"), ("time_ik", "IK")]


def pct(values, p):
    """Nearest-rank percentile (p in 0..100) of a non-empty list."""
    v = sorted(values)
    k = max(0, min(len(v) - 1, int(-(-p * len(v) // 100)) - 1))
    return v[k]


def fmt(x, digits=4):
    return "-" if x is None else f"{x:.{digits}f}"


def med(rs, key):
    v = [r[key] for r in rs if r.get(key) is not None]
    return statistics.median(v) if v else None


# per planner: label, all runs, solved runs (with a valid grasp), plan times of all runs
planners = []
for pid, name in db.execute("SELECT id, name FROM plannerConfigs ORDER BY id"):
    rows = db.execute("SELECT * FROM runs WHERE plannerid = ?", (pid,))
    names = [d[0] for d in rows.description]
    runs = [dict(zip(names, r)) for r in rows.fetchall()]
    if not runs:
        continue
    ok = [r for r in runs if r.get("solved") and (r.get("grasp_valid", 1) in (1, None))]
    times = [r["time"] for r in runs if r.get("time") is not None]
    # the planner's own solve() wall time (tools/SolveClock.h): OMPL's "time" adds a termination-checker
    # thread's start-up and last 1 ms sleep to every run
    solve = [r["time_solve"] for r in runs if r.get("time_solve") is not None]
    checked = [r["physics_pass"] for r in ok if r.get("physics_pass") is not None]
    planners.append({
        "label": name[len("geometric_"):] if name.startswith("geometric_") else name,
        "runs": runs, "ok": ok, "times": times, "solve": solve,
        "success": 100.0 * len(ok) / len(runs),
        "physics": 100.0 * sum(checked) / len(checked) if checked else None,
    })

print(f"{'planner':<12} {'runs':>4} {'success':>8} {'median s':>9} {'p95 s':>9} {'solve s':>9} {'rrt':>8} {'approach':>8} "
      f"{'scoring':>8} {'ik':>8} {'quality':>8} {'exec s':>7} {'exec/LB':>7}" + (f" {'physics':>8}" if physics else ""))
for p in planners:
    ok, times = p["ok"], p["times"]
    ratio = [r["arm_motion_duration"] / r["execution_lower_bound"] for r in ok
             if r.get("arm_motion_duration") and r.get("execution_lower_bound")]
    row = (f"{p['label']:<12} {len(p['runs']):>4} {p['success']:>7.1f}% "
           f"{fmt(statistics.median(times) if times else None):>9} {fmt(pct(times, 95) if times else None):>9} "
           f"{fmt(statistics.median(p['solve']) if p['solve'] else None):>9} {fmt(med(ok, 'time_rrt')):>8} {fmt(med(ok, 'time_approach')):>8} {fmt(med(ok, 'time_scoring')):>8} "
           f"{fmt(med(ok, 'time_ik')):>8} {fmt(med(ok, 'grasp_quality')):>8} {fmt(med(ok, 'execution_duration'), 2):>7} "
           f"{fmt(statistics.median(ratio) if ratio else None, 2):>7}")
    if physics:
        row += f" {'-' if p['physics'] is None else format(p['physics'], '.1f') + '%':>8}"
    print(row)
sys.stdout.flush()

try:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError:
    print("bench-report: matplotlib not found (install python3-matplotlib): no summary PNG", file=sys.stderr)
    sys.exit(0)

labels = [p["label"] for p in planners]
x = list(range(len(planners)))
fig, (a1, a2, a3) = plt.subplots(1, 3, figsize=(15, 4.8))
w = 0.4 if physics else 0.6
a1.bar([i - w / 2 if physics else i for i in x], [p["success"] for p in planners], w, label="solved, valid grasp",
       color="#4c72b0")
if physics:
    a1.bar([i + w / 2 for i in x], [p["physics"] or 0.0 for p in planners], w, label="physics pass (of solved)",
           color="#55a868")
a1.set_ylim(0, 125)  # room for the legend above the 100 % bars
a1.set_yticks(range(0, 101, 20))
a1.set_ylabel("%")
a1.set_title("success rate")
a1.legend(loc="upper center", ncol=2, fontsize=8)
# log axes: GraspRRT's 0.1-1 s and the others' milliseconds in one picture (a linear axis flattens the fast ones)
floor = 1e-5  # s; an impossible 0 s time is drawn at this floor
a2.boxplot([[max(t, floor) for t in p["times"]] or [floor] for p in planners], positions=x)
a2.set_yscale("log")
a2.set_ylabel("plan time (s, log)")
a2.set_title("plan time (all runs)")
for i, p in enumerate(planners):
    if p["times"]:
        m = statistics.median(p["times"])
        a2.annotate(f"{m * 1e3:.3g} ms", (i, max(m, floor)), textcoords="offset points", xytext=(14, 0),
                    fontsize=7, va="center")
# grouped (not stacked) bars on a log axis: every component stays visible; the label is the median total
bw = 0.8 / len(parts)
for k, (key, label) in enumerate(parts):
    v = [med(p["ok"], key) or 0.0 for p in planners]
    a3.bar([i - 0.4 + bw * (k + 0.5) for i in x], [max(t, floor) if t > 0 else 0.0 for t in v], bw, label=label)
for i, p in enumerate(planners):
    total = sum(med(p["ok"], key) or 0.0 for key, _ in parts)
    if total > 0:
        a3.annotate(f"{total * 1e3:.3g} ms", (i, total), textcoords="offset points", xytext=(0, 4), fontsize=7,
                    ha="center")
a3.set_yscale("log")
a3.set_ylabel("median time (s, log)")
a3.set_title("median breakdown (solved runs; label: sum)")
a3.legend(fontsize=8)
for a in (a1, a2, a3):
    a.set_xticks(x)
    a.set_xticklabels(labels, rotation=30, ha="right")
fig.suptitle(sys.argv[2].rsplit("/", 1)[-1])
fig.tight_layout()
fig.savefig(sys.argv[2], dpi=100)
print(f"summary:  {sys.argv[2]}")
EOF
