"""ompl_grasp: plan a grasp and the arm motion to it (WAM arm + BarrettHand, OMPL) from Python.

    import ompl_grasp
    p = ompl_grasp.Problem(robot="robots/wam7_bh280.urdf", scene="scenes/motion_bench_maker/table.yaml")
    r = p.plan(planner="BiGraspRRT", time=1.0, seed=1)
    if r.success:
        print(r.plan_time, r.grasp["quality"], r.path.shape, r.trajectory.shape)
    text = r.to_json()          # the JSON of ompl_grasp_plan --json (schema ompl_grasp_plan/1, docs/CLI.md)

A run is the command-line tool's run (the same C++ code, examples/tools runPlan): the same inputs and seed give
the same grasp, path and trajectory as `ompl_grasp_plan ... --seed N`. Bad input (files, fields, target, start,
planner, parameters) raises ValueError with the library's message, which names the file and the field. Planning
releases the GIL: Python threads plan in parallel. Sweeps over scenes, planners and seeds on a Dask cluster:
`python3 -m ompl_grasp.sweep` (ompl_grasp/sweep.py). See docs/PYTHON.md.
"""

import json as _json

import numpy as _np

from . import _core

__all__ = ["Problem", "PlanResult", "abstract", "scene_info", "planner_names", "physics_available",
           "set_log_level"]

planner_names = _core.planner_names
physics_available = _core.physics_available
set_log_level = _core.set_log_level


def scene_info(path):
    """The scene's `ompl_grasp:` block as the C++ loader reads it: dict with target, base ([x, y, z, yaw] or None),
    start (one value per arm joint, or None), hand_yaw and the object ids. Raises ValueError naming the file and field."""
    return _core.scene_info(str(path))


def _param_text(value):
    if isinstance(value, bool):
        return "1" if value else "0"
    return str(value)


def _array_or_none(value, ndim, arm_dof=7):
    if value is None:
        return None
    a = _np.asarray(value, dtype=float)
    if a.size == 0:
        return a.reshape((0, arm_dof) if ndim == 2 else (0,))
    return a


class PlanResult:
    """One planning run. Attribute names are the keys of ompl_grasp_plan's JSON (docs/CLI.md) with their meanings:
    success, reason, plan_time, grasp_state, pre_grasp_state (one value per arm joint, rad; None without a grasp), path,
    lift, retreat, raise ((N, n) arrays for n arm joints, rad), path_length, execution_duration, phases, certified, ... and

    - timing: the JSON's `breakdown` (rrt, approach, scoring, ik, certify in s; grasp_attempts, goal_roots)
    - grasp: None without a grasp, else a dict with quality, scorer, force_closure, form_closure_margin,
      internal_force_margin, spread, X_WG ({position (3,), quaternion_xyzw (4,)}), hand_joints and preshape (joint
      name -> rad, like the JSON), hand_joint_names, and contacts: {position (K, 3), normal (K, 3) numpy arrays in
      the world frame, link (K names), mu (K,)}
    - trajectory: the --trajectory CSV as an (M, 1 + n + hand joints) array for n arm joints: t (s), arm joints,
      hand joints (rad); trajectory_columns names them; trajectory_velocity holds t and the n arm joint velocities
      (rad/s)
    - to_json(indent=2): the CLI's JSON text; as_dict(): it parsed.
    """

    _ARRAYS_1D = ("grasp_state", "pre_grasp_state")
    _ARRAYS_2D = ("path", "lift", "retreat", "raise")

    def __init__(self, core):
        self._json_text = core["json"]
        self._data = _json.loads(self._json_text)
        self.trajectory = _np.asarray(core["trajectory"])
        self.trajectory_velocity = _np.asarray(core["trajectory_velocity"])
        self.trajectory_columns = list(core["trajectory_columns"])
        d = self._data
        for k in self._ARRAYS_1D:
            setattr(self, k, _array_or_none(d.get(k), 1))
        arm_dof = len(d.get("arm_joint_names") or []) or 7
        for k in self._ARRAYS_2D:
            setattr(self, k, _array_or_none(d.get(k), 2, arm_dof))
        self.timing = dict(d["breakdown"])
        self.grasp = self._grasp(d)

    @staticmethod
    def _grasp(d):
        if not d["success"]:
            return None
        contacts = d["contacts"]
        return {
            "quality": d["grasp_quality"],
            "scorer": d["scorer"],
            "force_closure": d["force_closure"],
            "form_closure_margin": d["form_closure_margin"],
            "internal_force_margin": d["internal_force_margin"],
            "spread": d["spread"],
            "finger_opening": d.get("finger_opening", 0.0),
            "X_WG": {"position": _np.asarray(d["X_WG"]["position"], dtype=float),
                     "quaternion_xyzw": _np.asarray(d["X_WG"]["quaternion_xyzw"], dtype=float)},
            "hand_joints": dict(d["hand_joints"]),
            "preshape": dict(d["preshape"]),
            "hand_joint_names": list(d["hand_joint_names"]),
            "contacts": {
                "position": _np.asarray([c["position"] for c in contacts], dtype=float).reshape(-1, 3),
                "normal": _np.asarray([c["normal"] for c in contacts], dtype=float).reshape(-1, 3),
                "link": [c["link"] for c in contacts],
                "mu": _np.asarray([c["mu"] for c in contacts], dtype=float),
            },
        }

    def __getattr__(self, name):
        # every other key of the CLI's JSON (only called when normal lookup fails)
        data = self.__dict__.get("_data")
        if data is not None and name in data:
            return data[name]
        raise AttributeError("PlanResult has no attribute %r (the JSON keys are in docs/CLI.md)" % name)

    def __dir__(self):
        return sorted(set(super().__dir__()) | set(self._data))

    def to_json(self, indent=2):
        """The JSON ompl_grasp_plan --json writes (schema ompl_grasp_plan/1; the file adds a final newline).
        indent=2 is the CLI's text exactly; another indent (None: one line) re-formats the same values."""
        if indent == 2:
            return self._json_text
        return _json.dumps(self._data, indent=indent)

    def as_dict(self):
        """The CLI's JSON as a dict (a copy)."""
        return _json.loads(self._json_text)

    def __repr__(self):
        if self.success:
            return "<PlanResult %s seed %d: success, plan %.4f s, quality %.4f>" % (
                self.planner, self.seed, self.plan_time, self.grasp["quality"])
        return "<PlanResult %s seed %d: no grasp (%s)>" % (self.planner, self.seed, self.reason)


class Problem:
    """A grasp planning problem: robot URDF, scene YAML and the object to grasp.

    target, base ([x, y, z, yaw], m and rad) and start (one value per arm joint, rad) default to the scene's `ompl_grasp:`
    block, like ompl_grasp_plan's --target, --base and --start; scorer is "epsilon" (default), "lp" or "harada".
    The constructor loads everything once to check it: a bad file or field raises ValueError with the library's
    message (naming the file and the field). A Problem is immutable and may be shared by threads."""

    def __init__(self, robot, scene, target=None, base=None, start=None, scorer=None):
        self.robot = str(robot)
        self.scene = str(scene)
        self.base = None if base is None else [float(v) for v in base]
        self.start = None if start is None else [float(v) for v in start]
        self.scorer = "" if scorer is None else str(scorer)
        self.target = _core.check_problem(self.robot, self.scene, "" if target is None else str(target),
                                          self.base, self.start, self.scorer)

    def plan(self, planner="BiGraspRRT", time=1.0, seed=1, params=None, certify="final", blend=True,
             validate_physics=False, target_velocity=None, modelled_attempt_time=0.0):
        """Plan a grasp and the arm motion to it, as `ompl_grasp_plan --planner PLANNER --time TIME --seed SEED
        --param k=v ...` does. params: planner parameters {key: value} (applied in order; values as strings, bools
        as 1/0). certify: "off" | "final" | "all" (--certify); blend=False is --no-blend; validate_physics runs the
        MuJoCo lift-and-shake check (its outcome in r.physics). Returns a PlanResult (r.success False when no
        grasp was found: r.reason says why). target_velocity: [vx, vy, vz] (m/s, world frame), as
        --target-velocity: the target moves (overriding the scene's target_motion) and an interception is planned
        (docs/CLI.md "Moving targets"; r.json has interception_time, grasp_time, execution_start).
        modelled_attempt_time: > 0 (s) plans the interception on a modelled clock, each attempt counting that long
        (--modelled-attempt-time: the same seed gives the same interception on any machine). Raises ValueError
        for bad input. Releases the GIL while planning."""
        pairs = [(str(k), _param_text(v)) for k, v in (params or {}).items()]
        velocity = None if target_velocity is None else [float(v) for v in target_velocity]
        core = _core.plan(self.robot, self.scene, self.target, self.base, self.start, self.scorer, str(planner),
                          float(time), int(seed), pairs, str(certify), bool(blend), bool(validate_physics),
                          velocity, float(modelled_attempt_time))
        return PlanResult(core)

    def __repr__(self):
        return "Problem(robot=%r, scene=%r, target=%r, base=%r, start=%r)" % (
            self.robot, self.scene, self.target, self.base, self.start)


def abstract(source, kind=None, seed=1, max_parts=3, scale=(1.0, 1.0, 1.0)):
    """Abstract a real object into primitives (ObjectAbstractor, goals/ObjectAbstraction.h, docs/ABSTRACTION.md).

    source: a file path (kind "mesh": OBJ, STL, PLY, DAE, ... scaled by scale; kind "points": PLY, PCD, XYZ;
    default by extension: .pcd and .xyz are points, everything else a mesh), an (N, 3) array of points, or a
    (vertices (N, 3), triangles (M, 3)) pair for a mesh. Returns the dict of ompl_grasp_abstract --json (same
    keys): size, points, parts (each: type, dimensions or vertices, position, quaternion_xyzw, fit_rms, fit_p95,
    size, points, candidates), candidates (every category's best fit to the whole object), hull_vertices, time.
    Raises ValueError for bad input (the message names the file). Releases the GIL while fitting."""
    if isinstance(source, (tuple, list)) and len(source) == 2 and not _np.isscalar(source[0]):
        vertices, triangles = source
        return _core.abstract_mesh(_np.asarray(vertices, dtype=float), _np.asarray(triangles, dtype=_np.int64),
                                   int(seed), int(max_parts))
    if isinstance(source, _np.ndarray) or (isinstance(source, (list, tuple)) and len(source) > 0):
        return _core.abstract_points(_np.asarray(source, dtype=float), int(seed), int(max_parts))
    path = str(source)
    if kind is None:
        kind = "points" if path.lower().endswith((".pcd", ".xyz")) else "mesh"
    if kind == "mesh":
        return _core.abstract_mesh_file(path, [float(s) for s in scale], int(seed), int(max_parts))
    if kind == "points":
        return _core.abstract_points_file(path, int(seed), int(max_parts))
    raise ValueError("abstract: kind must be 'mesh' or 'points', got %r" % (kind,))
