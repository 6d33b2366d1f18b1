"""ompl_grasp.Problem / PlanResult: fields, shapes, reproducibility, failures, and every kind of bad input."""
import json
import os

import numpy as np
import pytest

import ompl_grasp
from conftest import ROBOT, SOURCE_DIR, TABLE, CYLINDER, without_timing


def test_plan_result_fields():
    p = ompl_grasp.Problem(robot=ROBOT, scene=TABLE)
    assert p.target == "Can1"  # from the scene's ompl_grasp block
    r = p.plan(planner="BiGraspRRT", time=2.0, seed=1)
    assert r.success and r.reason == ""
    assert r.plan_time > 0
    assert set(r.timing) == {"rrt", "approach", "scoring", "ik", "certify", "grasp_attempts", "goal_roots"}
    assert r.timing["grasp_attempts"] >= 1
    assert r.seed == 1 and r.planner == "BiGraspRRT" and r.target == "Can1"
    g = r.grasp
    k = len(g["contacts"]["link"])
    assert k >= 2
    assert g["contacts"]["position"].shape == (k, 3) and g["contacts"]["normal"].shape == (k, 3)
    assert np.allclose(np.linalg.norm(g["contacts"]["normal"], axis=1), 1.0)
    assert g["contacts"]["mu"].shape == (k,)
    assert g["quality"] > 0 and g["force_closure"] is True
    assert g["finger_opening"] == 0.0  # the 0.06 m can fits the straight fingers
    assert set(g["hand_joints"]) == set(r.hand_joint_names) == set(g["hand_joint_names"])
    assert g["X_WG"]["position"].shape == (3,) and g["X_WG"]["quaternion_xyzw"].shape == (4,)
    assert r.grasp_state.shape == (7,) and r.pre_grasp_state.shape == (7,)
    assert r.path.ndim == 2 and r.path.shape[1] == 7 and len(r.path) >= 2
    assert np.array_equal(r.path[-1], r.grasp_state) and np.array_equal(r.path[-2], r.pre_grasp_state)
    assert r.lift.shape[1] == 7
    cols = r.trajectory_columns
    assert cols[0] == "t" and cols[1:8] == r.arm_joint_names and cols[8:] == r.hand_joint_names
    assert r.trajectory.shape == (r.trajectory_samples, len(cols))
    assert r.trajectory_velocity.shape == (r.trajectory_samples, 8)
    assert r.trajectory[0, 0] == 0.0 and abs(r.trajectory[-1, 0] - r.execution_duration) < r.trajectory_dt + 1e-9
    assert np.allclose(r.trajectory[0, 1:8], r.path[0])
    d = json.loads(r.to_json())
    assert d["schema"] == "ompl_grasp_plan/1" and d["seed"] == 1
    assert json.loads(r.to_json(indent=None)) == d == r.as_dict()
    assert r.grasp_quality == d["grasp_quality"]  # every JSON key is an attribute
    assert "success" in repr(r)
    with pytest.raises(AttributeError):
        r.no_such_key


def test_result_pickles():
    # results travel between processes (Dask, multiprocessing)
    import pickle

    r = ompl_grasp.Problem(robot=ROBOT, scene=CYLINDER).plan(time=2.0, seed=1)
    q = pickle.loads(pickle.dumps(r))
    assert q.to_json() == r.to_json() and np.array_equal(q.trajectory, r.trajectory)
    assert np.array_equal(q.grasp["contacts"]["position"], r.grasp["contacts"]["position"])


def test_same_seed_same_result_in_one_process():
    p = ompl_grasp.Problem(robot=ROBOT, scene=CYLINDER)
    a = p.plan(planner="BiGraspRRT", time=2.0, seed=3)
    p.plan(planner="RRTConnect", time=2.0, seed=4)
    b = p.plan(planner="BiGraspRRT", time=2.0, seed=3)
    assert a.success and without_timing(a.as_dict()) == without_timing(b.as_dict())
    assert np.array_equal(a.trajectory, b.trajectory)


def test_failed_plan_has_reason_and_no_grasp():
    p = ompl_grasp.Problem(robot=ROBOT, scene=CYLINDER)
    r = p.plan(planner="BiGraspRRT", time=0.2, seed=1, params={"min_quality": 1000})
    assert not r.success and r.reason
    assert r.grasp is None and r.grasp_state is None and r.pre_grasp_state is None
    assert r.trajectory.shape[0] == 0
    assert json.loads(r.to_json())["success"] is False


@pytest.mark.skipif(not ompl_grasp.physics_available(), reason="built without MuJoCo")
def test_validate_physics():
    r = ompl_grasp.Problem(robot=ROBOT, scene=CYLINDER).plan(time=2.0, seed=1, validate_physics=True)
    assert r.success and set(r.physics) == {"pass", "lifted", "drift_m", "reason"}
    assert r.physics["drift_m"] >= 0


def test_params_are_applied():
    p = ompl_grasp.Problem(robot=ROBOT, scene=CYLINDER, base=[0.0, 0.0, 0.5, 0.0],
                           start=[0, -1.9, 0, 3.0, 0, 0, 0])
    r = p.plan(planner="BiGraspRRT", time=2.0, seed=2, params={"range": 2.0, "new_goal_probability": 0.2})
    assert r.params == {"range": "2.0", "new_goal_probability": "0.2"}
    assert r.success


# ---- bad input: ValueError with the library's message ----

def test_bad_scene_field_names_file_and_field():
    bad = os.path.join(SOURCE_DIR, "tests", "data", "scenes", "bad_dimensions.yaml")
    with pytest.raises(ValueError) as e:
        ompl_grasp.Problem(robot=ROBOT, scene=bad)
    assert bad in str(e.value)
    assert "world.collision_objects[1].primitives[0].dimensions" in str(e.value)


def test_missing_scene_file(tmp_path):
    missing = str(tmp_path / "nope.yaml")
    with pytest.raises(ValueError, match="nope.yaml"):
        ompl_grasp.Problem(robot=ROBOT, scene=missing)


def test_malformed_scene_yaml(tmp_path):
    f = tmp_path / "broken.yaml"
    f.write_text("world: {collision_objects: [\n")
    with pytest.raises(ValueError, match="broken.yaml"):
        ompl_grasp.Problem(robot=ROBOT, scene=str(f))


def test_missing_robot_file(tmp_path):
    with pytest.raises(ValueError, match="missing.urdf"):
        ompl_grasp.Problem(robot=str(tmp_path / "missing.urdf"), scene=TABLE)


def test_unknown_target():
    with pytest.raises(ValueError, match="NoSuchObject"):
        ompl_grasp.Problem(robot=ROBOT, scene=TABLE, target="NoSuchObject")


def test_bad_start_and_base():
    with pytest.raises(ValueError, match="start"):
        ompl_grasp.Problem(robot=ROBOT, scene=TABLE, start=[0.0, 1.0])
    with pytest.raises(ValueError, match="start"):
        ompl_grasp.Problem(robot=ROBOT, scene=TABLE, start=[0, 9, 0, 3.0, 0, 0, 0])  # outside the joint limits
    with pytest.raises(ValueError, match="base"):
        ompl_grasp.Problem(robot=ROBOT, scene=TABLE, base=[0.0, 0.0])
    with pytest.raises(ValueError, match="base"):
        ompl_grasp.Problem(robot=ROBOT, scene=TABLE, base=[0.0, 0.0, float("nan"), 0.0])


def test_log_level():
    ompl_grasp.set_log_level("none")
    ompl_grasp.set_log_level("warn")
    with pytest.raises(ValueError, match="log level"):
        ompl_grasp.set_log_level("loud")


def test_bad_planner_params_time_seed_certify_scorer():
    p = ompl_grasp.Problem(robot=ROBOT, scene=CYLINDER)
    with pytest.raises(ValueError, match="NoPlanner"):
        p.plan(planner="NoPlanner")
    with pytest.raises(ValueError, match="bogus"):
        p.plan(planner="BiGraspRRT", params={"bogus": 1})
    with pytest.raises(ValueError, match="grasp_probability"):
        p.plan(planner="BiGraspRRT", params={"grasp_probability": 2})
    with pytest.raises(ValueError, match="time limit"):
        p.plan(planner="BiGraspRRT", time=0.0)
    with pytest.raises(ValueError, match="seed"):
        p.plan(planner="BiGraspRRT", seed=0)
    with pytest.raises(ValueError, match="certify"):
        p.plan(planner="BiGraspRRT", certify="sometimes")
    with pytest.raises(ValueError, match="scorer"):
        ompl_grasp.Problem(robot=ROBOT, scene=CYLINDER, scorer="best")


def test_scene_info():
    info = ompl_grasp.scene_info(TABLE)
    assert info["target"] == "Can1" and len(info["start"]) == 7 and len(info["base"]) == 4
    assert "Can1" in info["objects"]
    with pytest.raises(ValueError, match="nope.yaml"):
        ompl_grasp.scene_info("/nonexistent/nope.yaml")


def test_moving_target_interception():
    # as ompl_grasp_plan --target-velocity 0,-0.1,0 (issue 16): an interception on the table, times in the JSON
    p = ompl_grasp.Problem(robot=ROBOT, scene=TABLE)
    r = p.plan(planner="BiGraspRRT", time=5.0, seed=1, target_velocity=[0.0, -0.1, 0.0])
    assert r.success, r.reason
    assert r.target_velocity == [0.0, -0.1, 0.0]
    assert r.execution_start >= r.plan_time
    assert r.modelled_plan_time is None
    # on the modelled clock (each attempt 0.25 s): the same interception twice
    m1 = p.plan(planner="BiGraspRRT", time=5.0, seed=3, target_velocity=[0.0, -0.1, 0.0], modelled_attempt_time=0.25)
    m2 = p.plan(planner="BiGraspRRT", time=5.0, seed=3, target_velocity=[0.0, -0.1, 0.0], modelled_attempt_time=0.25)
    assert m1.success, m1.reason
    assert m1.interception_time == m2.interception_time and m1.execution_start == m2.execution_start
    assert m1.modelled_plan_time == 0.25 * len(m1.interception_attempts)
    assert m1.execution_start >= m1.modelled_plan_time
    with pytest.raises(ValueError, match="modelled_attempt_time"):
        p.plan(planner="BiGraspRRT", time=1.0, seed=1, target_velocity=[0.0, -0.1, 0.0], modelled_attempt_time=-1)
    assert abs(r.interception_time - r.execution_start - r.transfer_duration) < 1e-9
    assert r.interception_attempts[-1]["accepted"] is True
    assert "interception" in r.timing
    # a static run keeps the keys as None
    s = p.plan(planner="BiGraspRRT", time=2.0, seed=1)
    assert s.interception_time is None and s.target_velocity is None
    for bad, text in [([0.0, float("nan"), 0.0], "target_velocity: target velocity must be finite"),
                      ([0.0, 3.0, 0.0], "target_velocity: target speed 3 m/s exceeds the maximum 2 m/s"),
                      ([0.1, 0.0], "target_velocity: expected 3 values")]:
        with pytest.raises(ValueError, match=text):
            p.plan(planner="BiGraspRRT", time=1.0, seed=1, target_velocity=bad)


def test_six_joint_arm_shapes():
    """The bundled UR5e (6 joints): every arm array has 6 columns, the trajectory 1 + 6 + hand joints."""
    p = ompl_grasp.Problem(robot=os.path.join(SOURCE_DIR, "robots", "ur5e_2f85.urdf"), scene=TABLE)
    r = p.plan(planner="BiGraspRRT", time=5, seed=1)
    assert r.success, r.reason
    assert r.grasp_state.shape == (6,)
    assert r.path.shape[1] == 6 and r.lift.shape[1] == 6 and r.retreat.shape[1] == 6
    assert r.trajectory.shape[1] == len(r.trajectory_columns) == 1 + 6 + 2
    assert r.trajectory_velocity.shape[1] == 7
    with pytest.raises(ValueError, match="start: expected 6 values, got 7"):
        ompl_grasp.Problem(robot=os.path.join(SOURCE_DIR, "robots", "ur5e_2f85.urdf"), scene=TABLE,
                           start=[0, 0, 0, 0, 0, 0, 0])
