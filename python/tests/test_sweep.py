"""ompl_grasp.sweep: a 2-worker LocalCluster gives the serial run's rows; a killed worker loses no task and runs
none twice; a rerun skips finished tasks; bad input exits 2 with a message naming the option or file."""
import csv
import os
import re
import signal
import sqlite3
import subprocess
import sys
import time

import pytest

import ompl_grasp
from ompl_grasp import sweep
from conftest import ROBOT, SOURCE_DIR, SPHERE, CYLINDER, TABLE

# the columns that may differ between two runs of one task: wall-clock times and where it ran
VOLATILE = sweep.TIMING_COLUMNS | {"worker_pid", "worker_host", "task_seconds", "task_cpu_seconds"}


def scenes_dir(tmp_path, *scenes):
    d = tmp_path / "scenes"
    d.mkdir(exist_ok=True)
    for s in scenes:
        (d / os.path.basename(s)).symlink_to(s)
    return str(d / "*.yaml")


def config(tmp_path, out, scenes, planners, seeds, **extra):
    argv = ["--robot", ROBOT, "--scenes", scenes, "--planners", planners, "--seeds", seeds,
            "--out", str(tmp_path / out), "--time", "2"]
    for k, v in extra.items():
        if v is True:
            argv.append("--" + k.replace("_", "-"))
        else:
            argv += ["--" + k.replace("_", "-"), str(v)]
    return sweep.make_config(sweep.parse_args(argv))


def stable(rows):
    return {k: {c: v for c, v in r.items() if c not in VOLATILE} for k, r in rows.items()}


def test_local_cluster_matches_serial(tmp_path):
    scenes = scenes_dir(tmp_path, SPHERE, CYLINDER)
    serial = sweep.run(config(tmp_path, "serial", scenes, "BiGraspRRT,RRTConnect", "1-20", serial=True))
    dask = sweep.run(config(tmp_path, "dask", scenes, "BiGraspRRT,RRTConnect", "1-20", local_workers=2))
    assert serial["total"] == dask["total"] == 80
    assert not serial["failed"] and not dask["failed"]
    assert len(serial["rows"]) == len(dask["rows"]) == 80
    a, b = stable(serial["rows"]), stable(dask["rows"])
    assert set(a) == set(b)
    diff = {k[2:]: {c: (a[k][c], b[k][c]) for c in a[k] if a[k][c] != b[k][c]} for k in a if a[k] != b[k]}
    assert not diff, diff
    assert sum(r["solved"] for r in dask["rows"].values()) >= 72
    # the database in ompl_benchmark_statistics' schema, one experiment per scene, one config per planner
    db = sqlite3.connect(str(tmp_path / "dask" / "sweep.db"))
    assert sorted(n for (n,) in db.execute("SELECT name FROM plannerConfigs")) == [
        "geometric_BiGraspRRT", "geometric_RRTConnect"]
    assert db.execute("SELECT count(*) FROM experiments").fetchone() == (2,)
    assert db.execute("SELECT count(*) FROM runs").fetchone() == (80,)
    cols = {r[1] for r in db.execute("PRAGMA table_info(runs)")}
    assert {"time", "solved", "time_rrt", "grasp_quality", "execution_duration", "grasp_attempts"} <= cols
    # two worker processes did the work
    assert len({pid for (pid,) in db.execute("SELECT worker_pid FROM sweep_tasks")}) == 2
    with open(str(tmp_path / "dask" / "grasps.csv")) as f:
        rows = list(csv.DictReader(f))
    assert len(rows) == 80 and all(r["scene"] for r in rows)
    solved = [r for r in rows if r["success"] == "1"]
    assert solved and all(float(r["grasp_quality"]) > 0 and int(r["contact_count"]) >= 2 for r in solved)
    # the existing plots work on it: ompl_benchmark_statistics' PDF and scripts/bench-report.sh's table and PNG
    report = subprocess.run(["bash", os.path.join(SOURCE_DIR, "scripts", "bench-report.sh"),
                             str(tmp_path / "dask" / "sweep.db")], check=True, capture_output=True, text=True).stdout
    assert re.search(r"^BiGraspRRT +40 ", report, re.M) and re.search(r"^RRTConnect +40 ", report, re.M), report
    assert (tmp_path / "dask" / "sweep.pdf").stat().st_size > 10000
    assert (tmp_path / "dask" / "sweep.png").stat().st_size > 10000


def test_killed_worker_loses_no_task(tmp_path):
    # PRM plans for its whole time limit: the worker is killed while it plans. The cluster runs apart from the
    # sweep, which connects to its scheduler (--scheduler), as on a real cluster.
    import logging
    from distributed import LocalCluster

    scenes = scenes_dir(tmp_path, CYLINDER)
    cluster = LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None,
                           silence_logs=logging.CRITICAL)
    cfg = config(tmp_path, "kill", scenes, "PRM", "1-8", scheduler=cluster.scheduler_address)
    cfg["time"] = 0.3
    killed = {}

    def on_result(result, client):
        if killed:
            return
        busy = {w: ks for w, ks in client.processing().items() if ks}
        addr = sorted(busy)[0]
        pid = client.run(os.getpid, workers=[addr])[addr]
        killed.update(pid=pid, keys=list(busy[addr]))
        os.kill(pid, signal.SIGKILL)

    try:
        res = sweep.run(cfg, on_result=on_result)
    finally:
        cluster.close()
    assert killed and killed["keys"]
    assert not res["failed"]
    db = sqlite3.connect(str(tmp_path / "kill" / "sweep.db"))
    keys = db.execute("SELECT scene, target, planner, seed FROM sweep_tasks").fetchall()
    assert len(keys) == len(set(keys)) == 8
    assert db.execute("SELECT count(*) FROM runs").fetchone() == (8,)
    assert db.execute("SELECT count(*) FROM grasps").fetchone() == (8,)
    # the task the killed worker was planning was rerun by another worker
    pids = {k[3]: p for *k, p in db.execute("SELECT scene, target, planner, seed, worker_pid FROM sweep_tasks")}
    lost = [int(k.rsplit("-", 1)[1]) for k in killed["keys"]]
    assert all(pids[s] != killed["pid"] for s in lost), (killed, pids)


def test_resume_skips_done_tasks(tmp_path):
    scenes = scenes_dir(tmp_path, CYLINDER)
    first = sweep.run(config(tmp_path, "r", scenes, "BiGraspRRT", "1-3", serial=True))
    assert first["ran"] == 3 and first["done_before"] == 0
    db = sqlite3.connect(str(tmp_path / "r" / "sweep.db"))
    before = db.execute("SELECT * FROM sweep_tasks ORDER BY seed").fetchall()
    # the rest on a LocalCluster, two queries per Dask task (--chunk 2)
    second = sweep.run(config(tmp_path, "r", scenes, "BiGraspRRT", "1-5", local_workers=2, chunk=2))
    assert second["done_before"] == 3 and second["ran"] == 2 and len(second["rows"]) == 5
    after = db.execute("SELECT * FROM sweep_tasks ORDER BY seed").fetchall()
    assert after[:3] == before  # untouched
    third = sweep.run(config(tmp_path, "r", scenes, "BiGraspRRT", "1-5", serial=True))
    assert third["ran"] == 0 and third["done_before"] == 5
    assert db.execute("SELECT count(*) FROM runs").fetchone() == (5,)
    fresh = sweep.run(config(tmp_path, "fresh", scenes, "BiGraspRRT", "1-5", serial=True))
    assert stable(fresh["rows"]) == stable(third["rows"])


def test_killed_client_keeps_whole_results(tmp_path):
    # the client (the only writer) killed with SIGKILL mid-sweep: every stored task is whole, a rerun finishes
    scenes = scenes_dir(tmp_path, CYLINDER)
    out = tmp_path / "k"
    argv = [sys.executable, "-m", "ompl_grasp.sweep", "--robot", ROBOT, "--scenes", scenes, "--planners", "PRM",
            "--seeds", "1-12", "--time", "0.2", "--serial", "--out", str(out)]
    proc = subprocess.Popen(argv, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        deadline = time.monotonic() + 60
        stored = 0
        while stored < 3 and time.monotonic() < deadline and proc.poll() is None:
            time.sleep(0.05)
            if (out / "sweep.db").exists():
                try:
                    db = sqlite3.connect(str(out / "sweep.db"))
                    stored = db.execute("SELECT count(*) FROM sweep_tasks").fetchone()[0]
                    db.close()
                except sqlite3.OperationalError:  # tables not created yet
                    pass
        assert proc.poll() is None, "the sweep ended before it was killed"
        proc.send_signal(signal.SIGKILL)
    finally:
        proc.wait()
    db = sqlite3.connect(str(out / "sweep.db"))
    n = db.execute("SELECT count(*) FROM sweep_tasks").fetchone()[0]
    assert 3 <= n < 12
    assert db.execute("SELECT count(*) FROM runs").fetchone() == (n,)
    assert db.execute("SELECT count(*) FROM grasps").fetchone() == (n,)
    db.close()
    cfg = sweep.make_config(sweep.parse_args(argv[3:]))
    res = sweep.run(cfg)
    assert res["done_before"] == n and res["ran"] == 12 - n and len(res["rows"]) == 12


def test_bad_inputs(tmp_path, capsys):
    scenes = scenes_dir(tmp_path, CYLINDER)
    base = ["--robot", ROBOT, "--scenes", scenes, "--out", str(tmp_path / "bad"), "--serial"]
    cases = [
        (["--planners", "NoPlanner", "--seeds", "1"], "unknown planner 'NoPlanner'"),
        (["--planners", "BiGraspRRT,BiGraspRRT", "--seeds", "1"], "listed twice"),
        (["--planners", "BiGraspRRT", "--seeds", "5-1"], "--seeds"),
        (["--planners", "BiGraspRRT", "--seeds", "0"], "--seeds"),
        (["--planners", "BiGraspRRT", "--seeds", "1", "--time", "0"], "--time"),
        (["--planners", "BiGraspRRT", "--seeds", "1", "--param", "RRT.range=1"], "not in --planners"),
        (["--planners", "BiGraspRRT", "--seeds", "1", "--param", "range"], "key=value"),
        (["--planners", "BiGraspRRT", "--seeds", "1", "--scorer", "best"], "--scorer"),
        (["--planners", "BiGraspRRT", "--seeds", "1", "--chunk", "0"], "--chunk"),
        (["--planners", "BiGraspRRT", "--seeds", "1", "--param", "bogus=1"], "bogus"),
        (["--planners", "BiGraspRRT", "--seeds", "1", "--param", "grasp_probability=2"], "grasp_probability"),
    ]
    for extra, msg in cases:
        assert sweep.main(base + extra) == 2, extra
        assert msg in capsys.readouterr().err, (extra, msg)
    argv = ["--planners", "BiGraspRRT", "--seeds", "1"]
    assert sweep.main(["--robot", ROBOT, "--scenes", str(tmp_path / "none*.yaml"), "--out", str(tmp_path / "b"),
                       "--serial"] + argv) == 2
    assert "no file matches" in capsys.readouterr().err
    assert sweep.main(["--robot", str(tmp_path / "no.urdf"), "--scenes", scenes, "--out", str(tmp_path / "b"),
                       "--serial"] + argv) == 2
    assert "no.urdf" in capsys.readouterr().err
    # a scene without a target in its ompl_grasp block, and a broken scene: named
    notarget = tmp_path / "nt" / "plain.yaml"
    notarget.parent.mkdir()
    notarget.write_text("\n".join(l for l in open(TABLE).read().splitlines() if "target:" not in l) + "\n")
    assert sweep.main(["--robot", ROBOT, "--scenes", str(notarget), "--out", str(tmp_path / "b"), "--serial"]
                      + argv) == 2
    err = capsys.readouterr().err
    assert str(notarget) in err and "ompl_grasp.target" in err
    limits = tmp_path / "nt" / "outside.yaml"  # its start outside the joint limits
    limits.write_text(open(CYLINDER).read().replace("start: [0, -1.9, 0, 3.0, 0, 0, 0]",
                                                    "start: [0, 9, 0, 3.0, 0, 0, 0]"))
    assert sweep.main(["--robot", ROBOT, "--scenes", str(limits), "--out", str(tmp_path / "b"), "--serial"]
                      + argv) == 2
    err = capsys.readouterr().err
    assert str(limits) in err and "start" in err, err
    broken = tmp_path / "nt" / "broken.yaml"
    broken.write_text("world: {collision_objects: [\n")
    assert sweep.main(["--robot", ROBOT, "--scenes", str(broken), "--out", str(tmp_path / "b"), "--serial"]
                      + argv) == 2
    assert "broken.yaml" in capsys.readouterr().err
    # resuming with another --time is refused, naming the database and the option
    ok = ["--robot", ROBOT, "--scenes", scenes, "--out", str(tmp_path / "t"), "--serial", "--planners",
          "BiGraspRRT", "--seeds", "1"]
    assert sweep.main(ok + ["--time", "2"]) == 0
    capsys.readouterr()
    assert sweep.main(ok + ["--time", "3"]) == 2
    err = capsys.readouterr().err
    assert "sweep.db" in err and "--time" in err


@pytest.mark.skipif(not ompl_grasp.physics_available(), reason="built without MuJoCo")
def test_physics_outcome_in_runs_and_csv(tmp_path):
    scenes = scenes_dir(tmp_path, CYLINDER)
    res = sweep.run(config(tmp_path, "phys", scenes, "BiGraspRRT", "1-2", serial=True, validate_physics=True))
    assert len(res["rows"]) == 2
    for r in res["rows"].values():
        assert r["solved"] == 1 and r["physics_pass"] in (0, 1) and r["physics_drift"] >= 0
    with open(str(tmp_path / "phys" / "grasps.csv")) as f:
        rows = list(csv.DictReader(f))
    assert [r["physics_pass"] in ("0", "1") and float(r["physics_drift"]) >= 0 for r in rows] == [True, True]
