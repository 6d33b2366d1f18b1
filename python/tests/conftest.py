"""Shared paths of the ompl_grasp Python tests (ctest sets OMPL_GRASP_SOURCE_DIR, OMPL_GRASP_PLAN and PYTHONPATH;
run by hand: PYTHONPATH=build/python /usr/bin/python3 -m pytest python/tests)."""
import os

import pytest

SOURCE_DIR = os.environ.get("OMPL_GRASP_SOURCE_DIR",
                            os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))
ROBOT = os.path.join(SOURCE_DIR, "robots", "wam7_bh280.urdf")
TABLE = os.path.join(SOURCE_DIR, "scenes", "motion_bench_maker", "table.yaml")
SPHERE = os.path.join(SOURCE_DIR, "scenes", "shape_sphere.yaml")
CYLINDER = os.path.join(SOURCE_DIR, "scenes", "shape_cylinder.yaml")

# JSON keys (and breakdown keys) that hold wall-clock times: they differ between two runs of the same query
TIMING_KEYS = {"plan_time", "post_time", "total_time", "certify_time"}
TIMING_BREAKDOWN = {"rrt", "approach", "scoring", "ik", "certify"}


def without_timing(d):
    """A plan's JSON dict without its wall-clock fields (and without the input paths)."""
    out = {k: v for k, v in d.items() if k not in TIMING_KEYS}
    out["breakdown"] = {k: v for k, v in d["breakdown"].items() if k not in TIMING_BREAKDOWN}
    return out


@pytest.fixture
def paths():
    return {"source": SOURCE_DIR, "robot": ROBOT, "table": TABLE, "sphere": SPHERE, "cylinder": CYLINDER}
