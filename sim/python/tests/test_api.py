"""The Model's names and values, the Result's columns, and the GIL released during simulate
and rhs_batch."""

import threading
import time

import numpy as np
import pytest

import kanesim
from conftest import MODELS


def test_names_and_values():
    m = kanesim.load(MODELS / "pendulum_cart.mdl")
    assert m.name == "pendulum_cart" and m.engine == "generated"
    assert m.parameters == {"M": 2.0, "m1": 0.5, "m2": 0.5, "m3": 0.5, "l1": 0.5, "l2": 0.5, "l3": 0.5}
    assert m.coordinates == ["s", "q1", "q2", "q3"] and m.speeds == ["v", "u1", "u2", "u3"]
    assert m.states == m.coordinates + m.speeds
    assert m.inputs == ["F"] and m.input_values == {"F": 0.0}
    assert m.outputs == ["x_tip", "z_tip", "p_x"]
    m.set({"l1": 0.8, "F": 1.5, "q2": 0.25})
    assert m.parameters["l1"] == 0.8 and m.input_values["F"] == 1.5 and m.initial_state[2] == 0.25
    # a failed set leaves the values as they were
    with pytest.raises(kanesim.ModelError):
        m.set({"l2": 0.9, "M": -1.0})
    assert m.parameters["l2"] == 0.5
    sig = kanesim.load(MODELS / "base_excited.mdl")
    assert {"y_base", "y_base_dot", "y_base_ddot"} <= set(sig.inputs)


def test_result_columns_and_table():
    m = kanesim.load(MODELS / "pendulum.mdl")
    r = m.simulate(1.0, dt_out=0.3)
    assert r.keys() == ["t", "theta", "omega", "x_bob", "z_bob", "energy"]
    assert r.columns == r.keys()[1:]
    assert list(r.t) == [0.0, 0.3, 0.6, 0.9, 1.0]  # the decimal grid, closed at t_end
    assert "theta" in r and "nope" not in r and len(r) == 5
    table = r.to_numpy()
    assert table.shape == (5, 6)
    for k, name in enumerate(r.keys()):
        assert np.array_equal(table[:, k], r[name])
    with pytest.raises(KeyError, match="nope"):
        r["nope"]
    assert r.stats["steps"] > 0 and r.stats["rhs_evals"] > r.stats["steps"]


def largest_pause(work):
    """Runs `work` in a thread; returns (its wall time, the longest the main thread was
    kept from running Python meanwhile)."""
    done = threading.Event()
    elapsed = []

    def run():
        t0 = time.perf_counter()
        work()
        elapsed.append(time.perf_counter() - t0)
        done.set()

    th = threading.Thread(target=run)
    last = time.perf_counter()
    gap = 0.0
    th.start()
    while not done.is_set():
        now = time.perf_counter()
        gap = max(gap, now - last)
        last = now
        time.sleep(0.0005)
    th.join()
    return elapsed[0], gap


def test_the_gil_is_released_during_simulate_and_rhs_batch():
    c3 = kanesim.load(MODELS / "calibre3.mdl")
    wall, gap = largest_pause(lambda: c3.simulate(1.0, dt_out=1e-3))
    assert wall > 0.05
    assert gap < 0.25 * wall, (wall, gap)
    cart = kanesim.load(MODELS / "pendulum_cart.mdl")
    X = np.random.default_rng(3).uniform(-1, 1, (8, 2_000_000))
    wall, gap = largest_pause(lambda: cart.rhs_batch(0.0, X))
    assert wall > 0.05
    assert gap < 0.5 * wall, (wall, gap)


def test_engine_choice_and_operating_points():
    m = kanesim.load(MODELS / "pendulum_cart.mdl", engine="interpreted")
    assert m.engine == "interpreted"
    g = kanesim.load(MODELS / "pendulum_cart.mdl", set={"q1": 0.2})
    x = g.initial_state
    assert np.max(np.abs(m.rhs(0.0, x) - g.rhs(0.0, x))) < 1e-12
    eq = g.equilibrium()
    assert np.array_equal(g.linearize(at=eq).A, g.linearize(at="equilibrium").A)
    assert np.array_equal(g.linearize(at=eq).x, eq.x)


def test_a_progress_bar_only_when_asked_and_on_a_terminal():
    import os
    import pty
    import subprocess
    import sys

    code = (
        "import sys, kanesim\n"
        "m = kanesim.load('models/calibre3.mdl')\n"
        "m.simulate(4.0, dt_out=1e-3, progress=sys.argv[1] == 'yes')\n"
    )
    seen = {}
    for ask in ("yes", "no"):
        leader, follower = pty.openpty()
        p = subprocess.Popen([sys.executable, "-c", code, ask], cwd=MODELS.parent, stderr=follower)
        os.close(follower)
        chunks = []
        while True:
            try:
                data = os.read(leader, 4096)
            except OSError:
                break
            if not data:
                break
            chunks.append(data)
        assert p.wait() == 0
        os.close(leader)
        seen[ask] = b"".join(chunks).decode(errors="replace")
    assert "simulating" in seen["yes"]
    assert seen["no"] == ""
