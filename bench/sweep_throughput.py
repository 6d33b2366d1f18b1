"""Throughput of python3 -m ompl_grasp.sweep: the serial loop (--serial) against a LocalCluster of 1 and 2 worker
processes, and the per-task overhead of Dask distributed (empty tasks) and of the client's database writes.
docs/BENCHMARKS.md, "Sweeps on Dask".

    PYTHONPATH=build/python /usr/bin/python3 bench/sweep_throughput.py [--seeds 1-30] [--repeats 3] [--time 2]

Every sweep writes a fresh database under a temporary directory; the cluster start-up is not counted (the sweep
reports it apart). Prints one line per configuration (median of the repeats) and the load average.
"""
import argparse
import os
import statistics
import sys
import tempfile
import time

from ompl_grasp import sweep

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def noop(i):
    return i


def engine_overhead(workers, n):
    """Wall time per empty task through a LocalCluster of `workers` single-threaded processes (s)."""
    import logging
    from distributed import Client, LocalCluster, as_completed

    with LocalCluster(n_workers=workers, threads_per_worker=1, processes=True, dashboard_address=None,
                      silence_logs=logging.ERROR) as cluster, Client(cluster) as client:
        client.submit(noop, -1).result()  # warm
        t0 = time.perf_counter()
        futures = [client.submit(noop, i, pure=False) for i in range(n)]
        for f in as_completed(futures):
            f.result()
        return (time.perf_counter() - t0) / n


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--seeds", default="1-30")
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--time", default="2")
    ap.add_argument("--planners", default="BiGraspRRT")
    ap.add_argument("--noop-tasks", type=int, default=2000)
    args = ap.parse_args()
    base = ["--robot", os.path.join(ROOT, "robots", "wam7_bh280.urdf"), "--scenes",
            os.path.join(ROOT, "scenes", "shape_*.yaml"), "--planners", args.planners, "--seeds", args.seeds,
            "--time", args.time]
    print("load average before: %.2f %.2f %.2f" % os.getloadavg())
    configs = (("serial", ["--serial"]), ("1 worker", ["--local-workers", "1"]),
               ("2 workers", ["--local-workers", "2"]), ("2 w, chunk 8", ["--local-workers", "2", "--chunk", "8"]))
    runs = {name: [] for name, _ in configs}
    for _ in range(args.repeats):  # interleaved: the machine's speed drifts
        for name, extra in configs:
            with tempfile.TemporaryDirectory() as d:
                cfg = sweep.make_config(sweep.parse_args(base + extra + ["--out", d]))
                with open(os.devnull, "w") as null:
                    r = sweep.run(cfg, out=null, err=null)
                assert not r["failed"], r["failed"]
                rows = r["rows"].values()
                runs[name].append({"rate": r["ran"] / r["seconds"], "startup": r["startup_seconds"],
                                   "wall": statistics.mean(v["task_seconds"] for v in rows),
                                   "cpu": statistics.mean(v["task_cpu_seconds"] for v in rows), "n": r["total"]})
    results = {}
    for name, _ in configs:
        rs = runs[name]
        results[name] = statistics.median(x["rate"] for x in rs)
        print("%-12s %4d tasks: %6.1f tasks/s (median of %d: %s), start-up %.2f s, task wall %.1f ms, CPU %.1f ms"
              % (name, rs[0]["n"], results[name], len(rs), ", ".join("%.1f" % x["rate"] for x in rs),
                 statistics.median(x["startup"] for x in rs), 1e3 * statistics.median(x["wall"] for x in rs),
                 1e3 * statistics.median(x["cpu"] for x in rs)))
        sys.stdout.flush()
    for name in ("1 worker", "2 workers", "2 w, chunk 8"):
        print("%-12s / serial: %.2f" % (name, results[name] / results["serial"]))
    per1 = 1.0 / results["1 worker"] - 1.0 / results["serial"]
    print("per-task overhead of the engine (1 worker vs serial, from the rates): %.2f ms" % (1e3 * per1))
    for w in (1, 2):
        print("empty tasks, %d worker(s): %.3f ms per task (%d tasks)" % (
            w, 1e3 * engine_overhead(w, args.noop_tasks), args.noop_tasks))
    # the client's share: one transaction per result
    with tempfile.TemporaryDirectory() as d:
        cfg = sweep.make_config(sweep.parse_args(base + ["--serial", "--out", d, "--seeds", "1"]))
        task = sweep.make_tasks(cfg)[0]
        res = sweep.run_task(task, sweep._settings(cfg))
        db = sweep.SweepDB(os.path.join(d, "sweep.db"), cfg)
        n = 500
        t0 = time.perf_counter()
        for i in range(n):
            res["key"] = task[:3] + (10000 + i,)
            db.add(res)
        print("database write per result (one transaction): %.3f ms" % (1e3 * (time.perf_counter() - t0) / n))
        db.close()
    print("load average after: %.2f %.2f %.2f" % os.getloadavg())


if __name__ == "__main__":
    main()
