"""Same inputs and seed: Problem.plan gives what `ompl_grasp_plan --json` gives (every JSON field but the
wall-clock times), also after other plans in the same process."""
import json
import os
import subprocess
import sys

import pytest

import ompl_grasp
from conftest import ROBOT, TABLE, CYLINDER, SPHERE, without_timing

CLI = os.environ.get("OMPL_GRASP_PLAN")

CASES = [
    (TABLE, "BiGraspRRT", 2, {}),
    (CYLINDER, "RRTConnect", 5, {}),
    (SPHERE, "BiGraspRRT", 7, {"range": "1.5"}),
]


@pytest.mark.skipif(not CLI, reason="OMPL_GRASP_PLAN (the ompl_grasp_plan binary) not given")
@pytest.mark.parametrize("scene,planner,seed,params", CASES)
def test_same_json_as_cli(tmp_path, scene, planner, seed, params):
    out = tmp_path / "cli.json"
    cmd = [CLI, "--robot", ROBOT, "--scene", scene, "--planner", planner, "--time", "3", "--seed", str(seed),
           "--json", str(out)]
    for k, v in params.items():
        cmd += ["--param", "%s=%s" % (k, v)]
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
    cli = json.loads(out.read_text())

    p = ompl_grasp.Problem(robot=ROBOT, scene=scene)
    p.plan(planner="RRTConnect", time=3.0, seed=seed + 100)  # an earlier plan in this process changes nothing
    r = p.plan(planner=planner, time=3.0, seed=seed, params=params)
    py = json.loads(r.to_json())
    assert cli["success"] and py["success"]
    assert set(py) == set(cli)
    a, b = without_timing(py), without_timing(cli)
    diff = [k for k in a if a[k] != b[k]]
    assert not diff, {k: (a[k], b[k]) for k in diff}


@pytest.mark.skipif(not CLI, reason="OMPL_GRASP_PLAN (the ompl_grasp_plan binary) not given")
def test_shortcutting_uses_the_runs_seed(tmp_path):
    # the path shortcutting is seeded with the run's seed, as in the CLI (where it is the process's first and only
    # seed), not with ompl::RNG::getSeed(), which keeps the process's first seed (or a time-based one when an RNG
    # existed before the first setSeed, e.g. after Problem()): in a fresh process whose first plan had seed 23 (the
    # core call, before any Problem), the cylinder's seed-2 path came out shorter than the CLI's (6.524 against
    # 6.584 rad)
    out = tmp_path / "cli.json"
    subprocess.run([CLI, "--robot", ROBOT, "--scene", CYLINDER, "--planner", "BiGraspRRT", "--time", "3",
                    "--seed", "2", "--json", str(out)], check=True, stdout=subprocess.DEVNULL)
    code = ("import sys, ompl_grasp\n"
            "ompl_grasp._core.plan(sys.argv[1], sys.argv[2], '', None, None, '', 'BiGraspRRT', 3.0, 23, [], 'final',"
            " True, False)\n"
            "p = ompl_grasp.Problem(robot=sys.argv[1], scene=sys.argv[2])\n"
            "sys.stdout.write(p.plan(time=3.0, seed=2).to_json())\n")
    py = json.loads(subprocess.run([sys.executable, "-c", code, ROBOT, CYLINDER], check=True, capture_output=True,
                                   text=True).stdout)
    a, b = without_timing(py), without_timing(json.loads(out.read_text()))
    diff = [k for k in a if a[k] != b[k]]
    assert not diff, {k: (a[k], b[k]) for k in diff}
