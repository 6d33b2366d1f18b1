"""ompl_grasp.abstract: a mesh file, a point array and a (vertices, triangles) pair; bad input is a ValueError."""
import os

import numpy as np
import pytest

import ompl_grasp
from conftest import SOURCE_DIR


def test_mesh_file():
    a = ompl_grasp.abstract(os.path.join(SOURCE_DIR, "scenes", "objects", "l_bracket.obj"))
    assert a["schema"] == "ompl_grasp_abstract/1" and a["input"] == "mesh"
    assert 1 <= len(a["parts"]) <= 3
    for part in a["parts"]:
        assert part["position"].shape == (3,) and len(part["quaternion_xyzw"]) == 4
        assert part["fit_rms"] >= 0 and part["points"] > 0
    assert len(a["candidates"]) == 7
    assert a["hull_vertices"].ndim == 2 and a["hull_vertices"].shape[1] == 3


def test_point_array_sphere():
    rng = np.random.default_rng(1)  # seeded
    v = rng.normal(size=(2000, 3))
    pts = 0.05 * v / np.linalg.norm(v, axis=1, keepdims=True) + np.array([0.1, 0.2, 0.3])
    a = ompl_grasp.abstract(pts, seed=1)
    assert [p["type"] for p in a["parts"]] == ["sphere"]
    assert abs(a["parts"][0]["dimensions"][0] - 0.05) < 1e-3
    assert np.allclose(a["parts"][0]["position"], [0.1, 0.2, 0.3], atol=1e-3)
    assert ompl_grasp.abstract(pts, seed=1)["parts"][0]["dimensions"] == a["parts"][0]["dimensions"]  # seeded


def test_vertices_triangles_box():
    x, y, z = 0.05, 0.03, 0.1
    v = np.array([[sx * x, sy * y, sz * z] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)])
    f = np.array([[0, 2, 3], [0, 3, 1], [4, 5, 7], [4, 7, 6], [0, 1, 5], [0, 5, 4],
                  [2, 6, 7], [2, 7, 3], [0, 4, 6], [0, 6, 2], [1, 3, 7], [1, 7, 5]])
    a = ompl_grasp.abstract((v, f))
    assert [p["type"] for p in a["parts"]] == ["box"]
    assert np.allclose(sorted(a["parts"][0]["dimensions"]), sorted([2 * x, 2 * y, 2 * z]), atol=2e-3)


def test_bad_inputs():
    with pytest.raises(ValueError, match="nope.obj"):
        ompl_grasp.abstract("/nonexistent/nope.obj")
    with pytest.raises(ValueError, match="nope.xyz"):
        ompl_grasp.abstract("/nonexistent/nope.xyz")
    with pytest.raises(ValueError, match=r"\(N, 3\)"):
        ompl_grasp.abstract(np.zeros((20, 2)))
    with pytest.raises(ValueError):
        ompl_grasp.abstract(np.random.default_rng(2).normal(size=(5, 3)))  # fewer than 10 points
    with pytest.raises(ValueError, match="out of range"):
        ompl_grasp.abstract((np.zeros((3, 3)), np.array([[0, 1, 7]])))
    with pytest.raises(ValueError, match="kind"):
        ompl_grasp.abstract("x.obj", kind="cloud")
    with pytest.raises(ValueError, match="seed"):
        ompl_grasp.abstract(np.zeros((20, 3)), seed=0)
    bracket = os.path.join(SOURCE_DIR, "scenes", "objects", "l_bracket.obj")
    with pytest.raises(ValueError, match="maxParts"):
        ompl_grasp.abstract(bracket, max_parts=0)
    with pytest.raises(ValueError, match="scale"):
        ompl_grasp.abstract(bracket, scale=(1.0, 1.0))
