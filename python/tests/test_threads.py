"""Planning releases the GIL: two Python threads plan at the same time, and the main thread keeps running."""
import threading
import time

import numpy as np

import ompl_grasp
from conftest import ROBOT, TABLE

LIMIT = 1.2  # s: RRTstar optimises path length and plans for the whole time limit, so the two solves overlap


def test_two_threads_plan_in_parallel():
    p = ompl_grasp.Problem(robot=ROBOT, scene=TABLE)
    results, spans, errors = {}, {}, []

    def work(i):
        try:
            t0 = time.monotonic()
            results[i] = p.plan(planner="RRTstar", time=LIMIT, seed=10 + i)
            spans[i] = (t0, time.monotonic())
        except Exception as e:  # pragma: no cover - reported below
            errors.append(e)

    threads = [threading.Thread(target=work, args=(i,)) for i in range(2)]
    for t in threads:
        t.start()
    ticks = []
    while any(t.is_alive() for t in threads):
        ticks.append(time.monotonic())
        time.sleep(0.01)
    for t in threads:
        t.join()
    assert not errors, errors
    for i in range(2):
        r = results[i]
        assert r.plan_time >= 0.9 * LIMIT  # RRTstar used its whole time limit
        # whether RRTstar connects to a grasp within LIMIT depends on the machine's load (a fresh-clone CI run on
        # 2 busy cores once found 40 grasps and no path in 1.2 s): what this test checks is the threading
        if r.success:
            assert np.array_equal(r.path[-1], r.grasp_state)
        else:
            assert "no collision-free path" in r.reason, r.reason
    # both solves overlapped in time (no wall-clock bound: on a loaded machine two solves of LIMIT s may take
    # longer than 1.6 LIMIT even in parallel); with the GIL held during planning the main thread could not tick
    # while both were planning
    (a0, a1), (b0, b1) = spans[0], spans[1]
    assert max(a0, b0) < min(a1, b1)
    # and the main thread ran while both were planning
    inside = [t for t in ticks if max(a0, b0) + 0.1 < t < min(a1, b1) - 0.1]
    assert len(inside) >= 5, len(inside)
