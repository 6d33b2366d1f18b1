"""Same inputs and seed: Problem.plan gives what `ompl_grasp_plan --json` gives (every JSON field but the
wall-clock times), also after other plans in the same process."""
import json
import os
import subprocess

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
