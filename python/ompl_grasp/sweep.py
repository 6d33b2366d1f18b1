"""Grasp planning sweeps on a Dask cluster: one task per (scene, target, planner, seed).

    python3 -m ompl_grasp.sweep --robot robots/wam7_bh280.urdf --scenes 'scenes/shape_*.yaml' \\
        --planners BiGraspRRT,RRTConnect --seeds 1-1000 [--scheduler tcp://host:8786 | --local-workers N | --serial] \\
        --out DIR [--time T] [--param [PLANNER.]key=value ...] [--validate-physics]

Each scene's `ompl_grasp:` block gives the target, the robot base and the start (as for ompl_grasp_plan). The tasks
run on a dask.distributed Client: a LocalCluster of N single-threaded worker processes by default, or any running
scheduler (--scheduler). Only this process writes the results: DIR/sweep.db, an SQLite database in the schema of
ompl_benchmark_statistics (experiments, plannerConfigs, enums, runs, progress; one experiment per scene and target,
one plannerConfig per planner, one runs row per task, the property columns of ompl_grasp_benchmark) plus the
tables sweep_tasks (the task key of each run) and grasps (the grasp of each run), and DIR/grasps.csv (the grasps
table: pose, states, hand joints, contacts, quality, physics outcome). Every result is written in one transaction:
the database never holds half a task. A rerun skips the tasks already in the database (resume); a worker that dies
has its task rerun by Dask; a task is stored at most once (the key is the primary key of sweep_tasks).

Exit code 0 when every task is in the database, 1 when some task raised (its error is printed; a rerun retries it),
2 on bad input. See docs/PYTHON.md.
"""

import argparse
import csv
import glob
import hashlib
import json
import math
import os
import socket
import sqlite3
import statistics
import sys
import time as _time

SCHEMA_VERSION = "ompl_grasp_sweep/1"

# runs columns (ompl_grasp_benchmark's property names and types) -> how a task result fills them
RUN_COLUMNS = [
    ("time", "REAL"),                   # plan time: wall time of solve() (s)
    ("solved", "BOOLEAN"),              # a grasp and a path to it were found
    ("time_rrt", "REAL"),
    ("time_approach", "REAL"),
    ("time_scoring", "REAL"),
    ("time_ik", "REAL"),
    ("grasp_attempts", "INTEGER"),
    ("goal_roots", "INTEGER"),
    ("grasp_quality", "REAL"),
    ("grasp_valid", "BOOLEAN"),
    ("solution_length", "REAL"),        # rad, the executed path's joint-space length
    ("execution_duration", "REAL"),
    ("execution_lower_bound", "REAL"),
    ("arm_motion_duration", "REAL"),
    ("plan_and_execute_time", "REAL"),
    ("lift_ok", "BOOLEAN"),
    ("certified", "BOOLEAN"),
    ("time_certify", "REAL"),
    ("time_post", "REAL"),              # shortcutting + parameterisation + lift (s)
]
PHYSICS_COLUMNS = [("physics_pass", "BOOLEAN"), ("physics_drift", "REAL")]

# grasps table / CSV columns
GRASP_COLUMNS = (["scene", "target", "planner", "seed", "success", "reason", "plan_time", "scorer", "grasp_quality",
                  "force_closure", "form_closure_margin", "internal_force_margin", "spread",
                  "x_wg_px", "x_wg_py", "x_wg_pz", "x_wg_qx", "x_wg_qy", "x_wg_qz", "x_wg_qw"]
                 + ["grasp_q%d" % i for i in range(1, 8)] + ["pre_grasp_q%d" % i for i in range(1, 8)]
                 + ["hand_joints", "contact_count", "contact_links", "contacts",
                    "physics_pass", "physics_drift", "physics_reason"])

# the columns that hold wall-clock times (they differ between two runs of the same task)
TIMING_COLUMNS = {"time", "time_rrt", "time_approach", "time_scoring", "time_ik", "plan_and_execute_time",
                  "time_certify", "time_post", "plan_time"}


class SweepError(Exception):
    """Bad input of a sweep (exit 2); the message names the option, file or field."""


# ---------------------------------------------------------------------------------------------------------------
# inputs

def parse_seeds(text):
    """'1-1000', '7' or '1,3,10-12' -> sorted list of distinct ints >= 1 (SweepError otherwise)."""
    seeds = set()
    for part in str(text).split(","):
        part = part.strip()
        try:
            if "-" in part:
                a, b = part.split("-", 1)
                a, b = int(a), int(b)
                if a > b:
                    raise ValueError
                seeds.update(range(a, b + 1))
            else:
                seeds.add(int(part))
        except ValueError:
            raise SweepError("--seeds: expected N, A-B (A <= B) or a comma-separated list of them, got %r" % text)
    if not seeds or min(seeds) < 1 or max(seeds) >= 2 ** 32:
        raise SweepError("--seeds: seeds must be >= 1 and < 2^32, got %r" % text)
    return sorted(seeds)


def parse_params(items, planners):
    """['key=value', 'PLANNER.key=value', ...] -> {planner: [(key, value), ...]} in order."""
    out = {p: [] for p in planners}
    for item in items or []:
        if "=" not in item:
            raise SweepError("--param: expected [PLANNER.]key=value, got %r" % item)
        lhs, value = item.split("=", 1)
        lhs, value = lhs.strip(), value.strip()
        targets = planners
        if "." in lhs:
            planner, lhs = lhs.split(".", 1)
            if planner not in planners:
                raise SweepError("--param %s: planner %r is not in --planners" % (item, planner))
            targets = [planner]
        if not lhs or not value:
            raise SweepError("--param: expected [PLANNER.]key=value, got %r" % item)
        for p in targets:
            out[p].append((lhs, value))
    return out


def _core():
    from . import _core as core  # imported late: `--help` works without the compiled module
    return core


def find_scenes(pattern):
    paths = sorted(os.path.normpath(p) for p in glob.glob(pattern, recursive=True) if os.path.isfile(p))
    if not paths:
        raise SweepError("--scenes: no file matches %r" % pattern)
    return paths


def make_tasks(config):
    """The sweep's tasks, in (scene, planner, seed) order: (scene, target, planner, seed) tuples."""
    core = _core()
    known = core.planner_names()
    for p in config["planners"]:
        if p not in known:
            raise SweepError("--planners: unknown planner %r (known: %s)" % (p, ", ".join(known)))
    if len(set(config["planners"])) != len(config["planners"]):
        raise SweepError("--planners: a planner is listed twice: %s" % ",".join(config["planners"]))
    tasks = []
    for scene in config["scenes"]:
        try:
            info = core.scene_info(scene)
        except ValueError as e:
            raise SweepError(str(e))
        if not info["target"]:
            raise SweepError("scene %s: no ompl_grasp.target (the sweep takes target, base and start from the "
                             "scene's ompl_grasp block)" % scene)
        if info["start"] is None:
            raise SweepError("scene %s: no ompl_grasp.start (the sweep takes the start from the scene's ompl_grasp "
                             "block)" % scene)
        try:  # robot, scene and start together (a start in collision in this scene, ...): about 20 ms per scene
            core.check_problem(config["robot"], scene, info["target"], None, None, config["scorer"])
        except ValueError as e:
            raise SweepError(str(e) if scene in str(e) else "scene %s: %s" % (scene, e))
        if scene == config["scenes"][0]:
            # the planners and their --param values, once, before any task is submitted
            for planner in config["planners"]:
                try:
                    core.check_planner(config["robot"], scene, info["target"], planner,
                                       config["params"].get(planner, []), config["scorer"])
                except ValueError as e:
                    raise SweepError("%s (planner %s, --param %s)" % (
                        e, planner, " ".join("%s=%s" % kv for kv in config["params"].get(planner, [])) or "none"))
        for planner in config["planners"]:
            for seed in config["seeds"]:
                tasks.append((scene, info["target"], planner, seed))
    return tasks


def task_key(task):
    """A task is its key: the tuple (scene, target, planner, seed) (small: sweeps may hold millions)."""
    return tuple(task)


def dask_key(chunk, settings):
    """The Dask key of a chunk: its first task, the chunk size and a digest of the settings (two sweeps with other
    settings on one scheduler never share a result)."""
    digest = hashlib.sha1(json.dumps({k: v for k, v in settings.items() if k != "cwd"}, sort_keys=True)
                          .encode()).hexdigest()[:10]
    key = "ompl_grasp-%s-%s-%s-%s-%d" % ((digest,) + task_key(chunk[0]))
    return key if len(chunk) == 1 else "%s+%d" % (key, len(chunk) - 1)


def run_chunk(chunk, settings):
    """run_task for each task of a chunk (--chunk K), in order, in one Dask task. A task that raises ValueError
    (bad input: retrying cannot help) becomes {"key", "error"}; so does any other exception in a chunk of several
    (the others still run); in a chunk of one it propagates, and Dask retries the task (--retries)."""
    out = []
    for t in chunk:
        try:
            out.append(run_task(t, settings))
        except Exception as e:  # reported by the client, left for a rerun
            if len(chunk) == 1 and not isinstance(e, ValueError):
                raise
            out.append({"key": task_key(t), "error": "%s: %s" % (type(e).__name__, e)})
    return out


# ---------------------------------------------------------------------------------------------------------------
# the task (runs on a worker)

def run_task(task, settings):
    """Plan one (scene, target, planner, seed) and return plain Python data: the runs row and the grasp row.
    Runs on a Dask worker (or in-process with --serial)."""
    core = _core()
    scene, target, planner, seed = task
    t0, c0 = _time.perf_counter(), _time.thread_time()
    # the core call Problem.plan makes, without Problem's up-front check (the client checked the scenes)
    c = core.plan(settings["robot"], os.path.join(settings["cwd"], scene), target, None, None,
                  settings["scorer"], planner, float(settings["time"]), int(seed),
                  [tuple(kv) for kv in settings["params"].get(planner, [])], settings["certify"],
                  bool(settings["blend"]), bool(settings["validate_physics"]))
    d = json.loads(c["json"])
    ok = bool(d["success"])
    b = d["breakdown"]
    run = {
        "time": d["plan_time"], "solved": int(ok),
        "time_rrt": b["rrt"], "time_approach": b["approach"], "time_scoring": b["scoring"], "time_ik": b["ik"],
        "grasp_attempts": b["grasp_attempts"], "goal_roots": b["goal_roots"],
        "grasp_quality": d["grasp_quality"] if ok else None, "grasp_valid": int(ok),
        "solution_length": d["path_length"] if ok else None,
        "execution_duration": d["execution_duration"], "execution_lower_bound": d["execution_lower_bound"],
        "arm_motion_duration": d["arm_motion_duration"], "plan_and_execute_time": d["total_time"],
        "lift_ok": int(d["lift_ok"]) if ok else None,
        "certified": int(d["certified"]) if ok and d["certify_mode"] != "off" else None,
        "time_certify": d["certify_time"] if ok and d["certify_mode"] != "off" else None,
        "time_post": d["post_time"] if ok else None,
    }
    phys = d.get("physics")
    if settings["validate_physics"]:
        run["physics_pass"] = int(phys["pass"]) if phys else None
        run["physics_drift"] = phys["drift_m"] if phys else None
    grasp = {"scene": scene, "target": target, "planner": planner, "seed": seed,
             "success": int(ok), "reason": d["reason"], "plan_time": d["plan_time"], "scorer": d["scorer"]}
    if ok:
        pos, quat = d["X_WG"]["position"], d["X_WG"]["quaternion_xyzw"]
        grasp.update({
            "grasp_quality": d["grasp_quality"], "force_closure": int(d["force_closure"]),
            "form_closure_margin": d["form_closure_margin"], "internal_force_margin": d["internal_force_margin"],
            "spread": d["spread"],
            "x_wg_px": pos[0], "x_wg_py": pos[1], "x_wg_pz": pos[2],
            "x_wg_qx": quat[0], "x_wg_qy": quat[1], "x_wg_qz": quat[2], "x_wg_qw": quat[3],
            "hand_joints": json.dumps(d["hand_joints"]), "contact_count": len(d["contacts"]),
            "contact_links": " ".join(c["link"] for c in d["contacts"]), "contacts": json.dumps(d["contacts"]),
        })
        for i in range(7):
            grasp["grasp_q%d" % (i + 1)] = d["grasp_state"][i]
            grasp["pre_grasp_q%d" % (i + 1)] = d["pre_grasp_state"][i]
    if phys:
        grasp.update({"physics_pass": int(phys["pass"]), "physics_drift": phys["drift_m"],
                      "physics_reason": phys["reason"]})
    return {"key": task_key(task), "run": run, "grasp": grasp, "pid": os.getpid(), "host": socket.gethostname(),
            "task_seconds": _time.perf_counter() - t0, "task_cpu_seconds": _time.thread_time() - c0}


# ---------------------------------------------------------------------------------------------------------------
# the database (client process only)

class SweepDB:
    """DIR/sweep.db: ompl_benchmark_statistics' tables plus sweep_meta, sweep_tasks and grasps."""

    def __init__(self, path, config):
        self.path = path
        self.conn = sqlite3.connect(path)
        self.conn.execute("PRAGMA foreign_keys = ON")
        self.conn.execute("PRAGMA journal_mode = WAL")  # a commit is atomic; readers see whole results only
        self.conn.execute("PRAGMA synchronous = NORMAL")
        self.config = config
        with self.conn:
            self._create()
            self._check_meta()
        self.experiments = {}
        self.planners = {}

    def _create(self):
        c = self.conn
        # ompl_benchmark_statistics' schema (its readBenchmarkLog creates the same tables)
        c.executescript("""
            CREATE TABLE IF NOT EXISTS experiments
              (id INTEGER PRIMARY KEY AUTOINCREMENT, name VARCHAR(512), totaltime REAL, timelimit REAL,
               memorylimit REAL, runcount INTEGER, version VARCHAR(128), hostname VARCHAR(1024), cpuinfo TEXT,
               date DATETIME, seed VARCHAR(24), setup TEXT);
            CREATE TABLE IF NOT EXISTS plannerConfigs
              (id INTEGER PRIMARY KEY AUTOINCREMENT, name VARCHAR(512) NOT NULL, settings TEXT);
            CREATE TABLE IF NOT EXISTS enums
              (name VARCHAR(512), value INTEGER, description TEXT, PRIMARY KEY (name, value));
            CREATE TABLE IF NOT EXISTS runs
              (id INTEGER PRIMARY KEY AUTOINCREMENT, experimentid INTEGER, plannerid INTEGER,
               FOREIGN KEY (experimentid) REFERENCES experiments(id) ON DELETE CASCADE,
               FOREIGN KEY (plannerid) REFERENCES plannerConfigs(id) ON DELETE CASCADE);
            CREATE TABLE IF NOT EXISTS progress
              (runid INTEGER, time REAL, PRIMARY KEY (runid, time),
               FOREIGN KEY (runid) REFERENCES runs(id) ON DELETE CASCADE);
            CREATE TABLE IF NOT EXISTS sweep_meta (key TEXT PRIMARY KEY, value TEXT);
            CREATE TABLE IF NOT EXISTS sweep_tasks
              (scene TEXT NOT NULL, target TEXT NOT NULL, planner TEXT NOT NULL, seed INTEGER NOT NULL,
               runid INTEGER NOT NULL UNIQUE REFERENCES runs(id) ON DELETE CASCADE, worker_pid INTEGER,
               worker_host TEXT, task_seconds REAL, task_cpu_seconds REAL,
               PRIMARY KEY (scene, target, planner, seed));
            """)
        for table, cols in (("experiments", [("scene", "VARCHAR(512)"), ("target", "VARCHAR(128)"),
                                             ("scorer", "VARCHAR(16)")]),
                            ("runs", RUN_COLUMNS + (PHYSICS_COLUMNS if self.config["validate_physics"] else []))):
            have = {r[1] for r in c.execute("PRAGMA table_info(%s)" % table)}
            for name, typ in cols:
                if name not in have:
                    c.execute("ALTER TABLE %s ADD %s %s" % (table, name, typ))
        grasp_cols = ", ".join('"%s"' % n for n in GRASP_COLUMNS)
        c.execute("CREATE TABLE IF NOT EXISTS grasps (runid INTEGER PRIMARY KEY REFERENCES runs(id) "
                  "ON DELETE CASCADE, %s)" % grasp_cols)

    def _meta_items(self):
        cfg = self.config
        return {"schema": SCHEMA_VERSION, "robot": cfg["robot"], "time": repr(float(cfg["time"])),
                "params": json.dumps(cfg["params"], sort_keys=True), "scorer": cfg["scorer"] or "epsilon",
                "certify": cfg["certify"], "blend": str(int(cfg["blend"])),
                "validate_physics": str(int(cfg["validate_physics"]))}

    def _check_meta(self):
        stored = dict(self.conn.execute("SELECT key, value FROM sweep_meta"))
        want = self._meta_items()
        if not stored:
            self.conn.executemany("INSERT INTO sweep_meta VALUES (?, ?)", sorted(want.items()))
            return
        for k, v in want.items():
            if stored.get(k) != v:
                option = {"robot": "--robot", "time": "--time", "params": "--param", "scorer": "--scorer",
                          "certify": "--certify", "blend": "--no-blend", "validate_physics": "--validate-physics",
                          "schema": "schema"}[k]
                raise SweepError("%s was made with %s %s, this sweep has %s: use another --out to change it"
                                 % (self.path, option, stored.get(k), v))

    def done_keys(self):
        return {(s, t, p, int(n)) for s, t, p, n in
                self.conn.execute("SELECT scene, target, planner, seed FROM sweep_tasks")}

    def _experiment(self, scene, target):
        key = (scene, target)
        if key not in self.experiments:
            name = "ompl_grasp_%s_%s" % (os.path.splitext(os.path.basename(scene))[0].replace(" ", "_"), target)
            row = self.conn.execute("SELECT id FROM experiments WHERE scene = ? AND target = ?", key).fetchone()
            if row is None:
                cfg = self.config
                core = _core()
                setup = ("ompl_grasp.sweep: robot %s, scene %s, target %s, planners %s, time limit %g s, certify %s"
                         % (cfg["robot"], scene, target, ",".join(cfg["planners"]), cfg["time"], cfg["certify"]))
                cur = self.conn.execute(
                    "INSERT INTO experiments (name, totaltime, timelimit, memorylimit, runcount, version, hostname,"
                    " cpuinfo, date, seed, setup, scene, target, scorer) VALUES (?,?,?,?,?,?,?,?,?,?,?,?,?,?)",
                    (name, 0.0, float(cfg["time"]), 0.0, len(cfg["seeds"]), "OMPL " + core.ompl_version,
                     socket.gethostname(), _cpuinfo(), _time.strftime("%Y-%m-%d %H:%M:%S"), cfg["seeds_text"],
                     setup, scene, target, cfg["scorer"] or "epsilon"))
                row = (cur.lastrowid,)
            self.experiments[key] = row[0]
        return self.experiments[key]

    def _planner(self, planner):
        if planner not in self.planners:
            name = "geometric_" + planner
            settings = ";".join("%s = %s" % kv for kv in self.config["params"].get(planner, []))
            row = self.conn.execute("SELECT id FROM plannerConfigs WHERE name = ? AND settings = ?",
                                    (name, settings)).fetchone()
            if row is None:
                row = (self.conn.execute("INSERT INTO plannerConfigs (name, settings) VALUES (?, ?)",
                                         (name, settings)).lastrowid,)
            self.planners[planner] = row[0]
        return self.planners[planner]

    def add(self, result):
        """Store one task result in one transaction. False (nothing written) when its key is already stored."""
        scene, target, planner, seed = result["key"]
        try:
            with self.conn:
                eid = self._experiment(scene, target)
                pid = self._planner(planner)
                run = result["run"]
                cols = ["experimentid", "plannerid"] + list(run)
                cur = self.conn.execute("INSERT INTO runs (%s) VALUES (%s)" % (
                    ", ".join(cols), ", ".join("?" * len(cols))), [eid, pid] + list(run.values()))
                runid = cur.lastrowid
                self.conn.execute("INSERT INTO sweep_tasks VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?)",
                                  (scene, target, planner, seed, runid, result["pid"], result["host"],
                                   result["task_seconds"], result["task_cpu_seconds"]))
                g = result["grasp"]
                gcols = ["runid"] + [c for c in GRASP_COLUMNS if c in g]
                self.conn.execute("INSERT INTO grasps (%s) VALUES (%s)" % (
                    ", ".join('"%s"' % c for c in gcols), ", ".join("?" * len(gcols))),
                    [runid] + [g[c] for c in gcols[1:]])
        except sqlite3.IntegrityError:
            # the transaction was rolled back; the cached ids may name rows of the rolled-back transaction
            self.experiments.clear()
            self.planners.clear()
            if self.conn.execute("SELECT 1 FROM sweep_tasks WHERE scene = ? AND target = ? AND planner = ? AND "
                                 "seed = ?", result["key"]).fetchone():
                return False
            raise
        return True

    def finish(self, seconds):
        with self.conn:
            for eid in set(self.experiments.values()):
                self.conn.execute("UPDATE experiments SET totaltime = totaltime + ? WHERE id = ?", (seconds, eid))

    def export_csv(self, path):
        rows = self.conn.execute("SELECT %s FROM grasps ORDER BY scene, target, planner, seed" %
                                 ", ".join('"%s"' % c for c in GRASP_COLUMNS)).fetchall()
        tmp = path + ".tmp"
        with open(tmp, "w", newline="") as f:
            w = csv.writer(f)
            w.writerow(GRASP_COLUMNS)
            for r in rows:
                w.writerow(["" if v is None else v for v in r])
        os.replace(tmp, path)
        return len(rows)

    def rows(self, keys=None):
        """{key: {runs columns..., grasp columns...}} of the stored tasks (all, or those in keys)."""
        cur = self.conn.execute(
            "SELECT t.scene, t.target, t.planner, t.seed, t.worker_pid, t.worker_host, t.task_seconds, "
            "t.task_cpu_seconds, r.*, g.* FROM sweep_tasks t JOIN runs r ON r.id = t.runid "
            "JOIN grasps g ON g.runid = t.runid")
        names = [d[0] for d in cur.description]
        out = {}
        for row in cur:
            key = (row[0], row[1], row[2], int(row[3]))
            if keys is None or key in keys:
                rec = {}
                for n, v in zip(names[4:], row[4:]):
                    if n not in ("id", "runid", "experimentid", "plannerid"):
                        rec[n] = v
                out[key] = rec
        return out

    def close(self):
        self.conn.close()


def _cpuinfo():
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    return line.split(":", 1)[1].strip() + " (%d cores)" % os.cpu_count()
    except OSError:
        pass
    return ""


# ---------------------------------------------------------------------------------------------------------------
# progress and summary

class Progress:
    def __init__(self, total, stream=sys.stderr):
        self.total, self.done, self.failed = total, 0, 0
        self.stream = stream
        self.tty = hasattr(stream, "isatty") and stream.isatty()
        self.t0 = _time.perf_counter()
        self.last = self.t0
        self.step = max(1, total // 10)

    def update(self, ok=True):
        if ok:
            self.done += 1
        else:
            self.failed += 1
        n = self.done + self.failed
        now = _time.perf_counter()
        if self.tty and now - self.last < 0.2 and n < self.total:
            return
        if not self.tty and n % self.step and n < self.total and now - self.last < 10.0:
            return
        self.last = now
        rate = n / max(now - self.t0, 1e-9)
        eta = (self.total - n) / rate if rate > 0 else float("inf")
        line = "sweep: %d/%d tasks, %d failed, %.1f tasks/s, ETA %.0f s" % (n, self.total, self.failed, rate, eta)
        self.stream.write(("\r" + line + "   ") if self.tty else line + "\n")
        if self.tty and n >= self.total:
            self.stream.write("\n")
        self.stream.flush()


def _median(v):
    return statistics.median(v) if v else None


def _pct(v, p):
    v = sorted(v)
    if not v:
        return None
    k = max(0, min(len(v) - 1, int(math.ceil(p * len(v) / 100.0)) - 1))
    return v[k]


def summary_table(rows):
    """Per scene / target / planner: runs, success, median and p95 plan time, median quality and execution."""
    groups = {}
    for (scene, target, planner, _seed), r in sorted(rows.items()):
        groups.setdefault((scene, target, planner), []).append(r)
    fmt = lambda v, spec: "-" if v is None else format(v, spec)  # noqa: E731
    lines = ["%-40s %-12s %5s %8s %9s %9s %8s %8s" % ("scene (target)", "planner", "runs", "success", "median s",
                                                     "p95 s", "quality", "exec s")]
    for (scene, target, planner), rs in groups.items():
        ok = [r for r in rs if r["solved"]]
        times = [r["time"] for r in rs]
        label = "%s (%s)" % (os.path.basename(scene), target)
        lines.append("%-40s %-12s %5d %7.1f%% %9s %9s %8s %8s" % (
            label[:40], planner, len(rs), 100.0 * len(ok) / len(rs), fmt(_median(times), ".4f"),
            fmt(_pct(times, 95), ".4f"), fmt(_median([r["grasp_quality"] for r in ok]), ".4f"),
            fmt(_median([r["execution_duration"] for r in ok if r["execution_duration"] is not None]), ".2f")))
    return "\n".join(lines)


# ---------------------------------------------------------------------------------------------------------------
# the sweep

def _settings(config):
    return {k: config[k] for k in ("robot", "time", "params", "scorer", "certify", "blend", "validate_physics")} | {
        "cwd": os.getcwd()}


def _make_client(config):
    import logging
    from distributed import Client, LocalCluster

    if config["scheduler"]:
        return Client(config["scheduler"]), None
    cluster = LocalCluster(n_workers=config["local_workers"], threads_per_worker=1, processes=True,
                           dashboard_address=None, silence_logs=logging.ERROR)
    return Client(cluster), cluster


def run(config, client=None, on_result=None, out=sys.stdout, err=sys.stderr):
    """Run a sweep (config as made by parse_args / make_config). With client=None a client is made from config
    (--scheduler, --local-workers) unless config['serial']. on_result(result, client) is called after each stored
    result (tests use it). Returns a dict: total, done_before, ran, failed (list of (key, error text)), seconds,
    rows (of the whole sweep, from the database)."""
    tasks = make_tasks(config)
    os.makedirs(config["out"], exist_ok=True)
    db = SweepDB(os.path.join(config["out"], "sweep.db"), config)
    own_client, cluster = None, None
    try:
        done = db.done_keys()
        todo = [t for t in tasks if task_key(t) not in done]
        err.write("sweep: %d tasks (%d scenes x %d planners x %d seeds), %d already in %s, %d to run\n" % (
            len(tasks), len(config["scenes"]), len(config["planners"]), len(config["seeds"]), len(tasks) - len(todo),
            db.path, len(todo)))
        settings = _settings(config)
        progress = Progress(len(todo), err)
        failed = []
        t0 = _time.perf_counter()
        startup = 0.0
        if todo and config["serial"]:
            for t in todo:
                try:
                    result = run_task(t, settings)
                except Exception as e:  # a task that raises is reported and left for a rerun
                    failed.append((task_key(t), "%s: %s" % (type(e).__name__, e)))
                    progress.update(False)
                    continue
                db.add(result)
                progress.update(True)
                if on_result:
                    on_result(result, None)
        elif todo:
            from distributed import as_completed

            if client is None:
                own_client, cluster = _make_client(config)
                client = own_client
                startup = _time.perf_counter() - t0
                t0 = _time.perf_counter()  # throughput: from a ready cluster
                progress.t0 = t0
            workers = client.scheduler_info().get("workers", {})
            threaded = sorted(a for a, w in workers.items() if w.get("nthreads", 1) > 1)
            if threaded:
                # OMPL's seed generator is one per process: plans that overlap in one process draw their RNG seeds
                # from it in an order that depends on timing
                err.write("sweep: warning: %d worker(s) run several threads (%s): tasks planning at the same time in "
                          "one process are not reproducible from their seeds; start workers with --nthreads 1\n"
                          % (len(threaded), threaded[0]))
            window = max(64, 16 * max(1, len(workers)))
            k = config["chunk"]
            chunks = iter([todo[i:i + k] for i in range(0, len(todo), k)])
            by_key = {}

            def submit(chunk):
                f = client.submit(run_chunk, chunk, settings, key=dask_key(chunk, settings),
                                  retries=config["retries"], pure=False)
                by_key[f.key] = chunk
                return f

            pending = as_completed([submit(c) for _, c in zip(range(max(1, window // k)), chunks)])
            for f in pending:
                chunk = by_key.pop(f.key)
                if f.status == "error":
                    for t in chunk:
                        failed.append((task_key(t), "%s: %s" % (type(f.exception()).__name__, f.exception())))
                        progress.update(False)
                else:
                    for result in f.result():
                        if "error" in result:
                            failed.append((tuple(result["key"]), result["error"]))
                            progress.update(False)
                            continue
                        db.add(result)
                        progress.update(True)
                        if on_result:
                            on_result(result, client)
                f.release()
                nxt = next(chunks, None)
                if nxt is not None:
                    pending.add(submit(nxt))
        seconds = _time.perf_counter() - t0
        db.finish(seconds)
        ncsv = db.export_csv(os.path.join(config["out"], "grasps.csv"))
        keys = {task_key(t) for t in tasks}
        rows = db.rows(keys)
        ran = len(todo) - len(failed)
        out.write("sweep: ran %d task(s) in %.2f s (%.2f tasks/s%s), %d failed; %d of %d tasks in the database; "
                  "%s (%d grasps)\n" % (ran, seconds, ran / seconds if seconds > 0 else 0.0,
                                        ", after %.2f s to start or reach the cluster" % startup if startup else "",
                                        len(failed), len(rows), len(tasks), os.path.join(config["out"], "grasps.csv"),
                                        ncsv))
        for key, text in failed[:20]:
            err.write("sweep: task %s failed: %s\n" % ("/".join(map(str, key)), text))
        if rows:
            out.write(summary_table(rows) + "\n")
        return {"total": len(tasks), "done_before": len(tasks) - len(todo), "ran": ran, "failed": failed,
                "seconds": seconds, "startup_seconds": startup, "rows": rows}
    finally:
        db.close()
        if own_client is not None:
            own_client.close()
        if cluster is not None:
            cluster.close()


def parse_args(argv=None):
    ap = argparse.ArgumentParser(prog="python3 -m ompl_grasp.sweep", description=__doc__.split("\n\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--robot", required=True, help="robot URDF")
    ap.add_argument("--scenes", required=True, help="glob of scene YAML files (quote it; ** recurses)")
    ap.add_argument("--planners", required=True, help="comma-separated planner names")
    ap.add_argument("--seeds", required=True, help="seeds: N, A-B or a comma list (e.g. 1-1000)")
    where = ap.add_mutually_exclusive_group()
    where.add_argument("--scheduler", help="address of a running Dask scheduler (tcp://host:8786)")
    where.add_argument("--local-workers", type=int, help="worker processes of the LocalCluster (default: cores)")
    where.add_argument("--serial", action="store_true", help="no Dask: run the tasks one after the other here")
    ap.add_argument("--out", required=True, help="output directory (sweep.db, grasps.csv)")
    ap.add_argument("--time", type=float, default=1.0, help="planning time limit per task (s, default 1)")
    ap.add_argument("--param", action="append", default=[], help="[PLANNER.]key=value planner parameter")
    ap.add_argument("--scorer", default="", help="epsilon, lp or harada (default epsilon)")
    ap.add_argument("--certify", default="final", choices=["off", "final", "all"])
    ap.add_argument("--no-blend", action="store_true", help="stop at every corner of the transfer")
    ap.add_argument("--validate-physics", action="store_true", help="MuJoCo lift-and-shake check of each grasp")
    ap.add_argument("--retries", type=int, default=2, help="Dask retries of a task that raised (default 2)")
    ap.add_argument("--chunk", type=int, default=1,
                    help="queries per Dask task (default 1; more amortise the engine's per-task cost on short "
                         "queries)")
    return ap.parse_args(argv)


def make_config(args):
    if not (args.time > 0 and math.isfinite(args.time)):
        raise SweepError("--time must be a finite number of seconds > 0, got %r" % args.time)
    if args.local_workers is not None and args.local_workers < 1:
        raise SweepError("--local-workers must be >= 1, got %d" % args.local_workers)
    if args.chunk < 1:
        raise SweepError("--chunk must be >= 1, got %d" % args.chunk)
    if args.retries < 0:
        raise SweepError("--retries must be >= 0, got %d" % args.retries)
    if not os.path.isfile(args.robot):
        raise SweepError("--robot %s: no such file" % args.robot)
    planners = [p.strip() for p in args.planners.split(",") if p.strip()]
    if not planners:
        raise SweepError("--planners: no planner given")
    if args.scorer and args.scorer not in ("epsilon", "lp", "harada"):
        raise SweepError("--scorer must be epsilon, lp or harada, got %r" % args.scorer)
    if args.validate_physics and not _core().physics_available():
        raise SweepError("--validate-physics: built without MuJoCo (OMPL_GRASP_WITH_MUJOCO=OFF)")
    return {
        "robot": os.path.abspath(args.robot), "scenes": find_scenes(args.scenes), "planners": planners,
        "seeds": parse_seeds(args.seeds), "seeds_text": args.seeds, "scheduler": args.scheduler,
        "local_workers": args.local_workers or os.cpu_count() or 1, "serial": args.serial, "out": args.out,
        "time": args.time, "params": parse_params(args.param, planners), "scorer": args.scorer,
        "certify": args.certify, "blend": not args.no_blend, "validate_physics": args.validate_physics,
        "retries": args.retries, "chunk": args.chunk,
    }


def main(argv=None):
    args = parse_args(argv)
    try:
        config = make_config(args)
        result = run(config)
    except SweepError as e:
        sys.stderr.write("error: %s\n" % e)
        return 2
    except KeyboardInterrupt:
        sys.stderr.write("\nsweep: interrupted; every stored result is complete, rerun the same command to go on\n")
        return 130
    return 1 if result["failed"] else 0


if __name__ == "__main__":
    sys.exit(main())
