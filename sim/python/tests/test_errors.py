"""Bad input raises a Python exception naming the problem; nothing crashes the interpreter."""

import math
import os
import subprocess
import sys

import numpy as np
import pytest

import kanesim
from conftest import MODELS

BAD = """model bad "a body with an unknown unit"

param m = 1 kg
param l = 1 m

body bob {
  parent N
  joint  revolute y coord theta speed omega
  mass   m
  cm     (0, 0, -l furlongs)
}
"""


def test_a_malformed_model_raises_model_error_with_its_line(tmp_path):
    with pytest.raises(kanesim.ModelError) as info:
        kanesim.Model.from_text(BAD, name="bad.mdl")
    e = info.value
    assert isinstance(e, ValueError)
    assert (e.line, e.column) == (10, 20)
    assert e.file == "bad.mdl"
    assert "furlongs" in e.message
    assert "bad.mdl:10:20" in str(e) and "bad.mdl:10:20" in e.diagnostic
    path = tmp_path / "bad.mdl"
    path.write_text(BAD)
    with pytest.raises(kanesim.ModelError) as info:
        kanesim.load(path)
    assert info.value.line == 10 and info.value.file == str(path)


def test_model_error_has_the_line_the_cli_reports(cli, tmp_path):
    path = tmp_path / "bad.mdl"
    path.write_text(BAD.replace("-l furlongs", "-l") .replace("mass   m", "mass   m\n  frobnicate 3"))
    import subprocess as sp

    p = sp.run([str(cli.exe), "check", str(path)], capture_output=True, text=True)
    assert p.returncode == 1
    with pytest.raises(kanesim.ModelError) as info:
        kanesim.load(path)
    e = info.value
    assert f"{path}:{e.line}:{e.column}" in p.stderr
    assert e.diagnostic.strip() == p.stderr.strip()


def test_a_set_value_the_model_cannot_have_points_at_its_line():
    with pytest.raises(kanesim.ModelError) as info:
        kanesim.load(MODELS / "pendulum.mdl", set={"m": 0.0})
    e = info.value
    assert "zero mass" in str(e) and "m=0" in str(e)
    assert e.line == 24  # `mass m` of body bob
    with pytest.raises(ValueError, match="nope"):
        kanesim.load(MODELS / "pendulum.mdl", set={"nope": 1.0})
    with pytest.raises(ValueError, match="NAME=VALUE"):
        kanesim.load(MODELS / "pendulum.mdl", set=["theta"])
    assert kanesim.load(MODELS / "pendulum.mdl", set=["theta=0.5"]).initial_state[0] == 0.5


def test_bad_arguments_name_the_argument_and_value():
    m = kanesim.load(MODELS / "pendulum_cart.mdl")
    for kwargs, words in [
        ({"t_end": -1.0}, ["t_end", "-1"]),
        ({"t_end": 1.0, "dt_out": 0.0}, ["dt_out", "0"]),
        ({"t_end": 1.0, "rtol": math.nan}, ["rtol", "NaN"]),
        ({"t_end": 1.0, "method": "euler"}, ["method", "euler"]),
        ({"t_end": 1.0, "method": "rk4"}, ["rk4", "dt"]),
        ({"t_end": 1e9, "dt_out": 1e-3}, ["max_samples"]),
        ({"t_end": 1.0, "inputs": {"G": ([0, 1], [0, 1])}}, ["G"]),
        ({"t_end": 2.0, "inputs": {"F": ([0, 1], [0, 1])}}, ["F", "[0, 2]"]),
        ({"t_end": 1.0, "interp": "spline"}, ["interp", "spline"]),
    ]:
        with pytest.raises(ValueError) as info:
            m.simulate(**kwargs)
        for w in words:
            assert w in str(info.value), (kwargs, str(info.value))
    with pytest.raises(ValueError, match="t must be a finite number, got NaN"):
        m.rhs(math.nan, np.zeros(8))
    with pytest.raises(ValueError, match="t must be a finite number, got inf"):
        m.mass_matrix(math.inf, np.zeros(8))
    with pytest.raises(ValueError, match="x must have 8 entries .*got 3"):
        m.rhs(0.0, [1.0, 2.0, 3.0])
    with pytest.raises(ValueError, match="n_states = 8"):
        m.rhs_batch(0.0, np.zeros((3, 4)))
    with pytest.raises(ValueError, match="one time per column"):
        m.rhs_batch(np.zeros(3), np.zeros((8, 4)))
    with pytest.raises(ValueError, match='"G" is not an input'):
        m.rhs(0.0, np.zeros(8), inputs={"G": 1.0})
    with pytest.raises(ValueError, match="free coordinate"):
        m.equilibrium(free=["nope"])
    with pytest.raises(ValueError, match="at must be"):
        m.linearize(at="somewhere")
    with pytest.raises(ValueError, match="format"):
        m.equations(format="latex")
    with pytest.raises(ValueError, match="engine"):
        kanesim.load(MODELS / "pendulum.mdl", engine="fast")
    with pytest.raises(FileNotFoundError, match="no_such.mdl"):
        kanesim.load("no_such.mdl")
    text = (MODELS / "pendulum.mdl").read_text() + "# edited\n"
    with pytest.raises(kanesim.ModelError, match="not compiled"):
        kanesim.Model.from_text(text, engine="generated")


def test_failures_of_the_numbers_raise_exceptions():
    m = kanesim.load(MODELS / "pendulum_cart.mdl")
    x = np.zeros(8)
    x[1] = math.nan
    with pytest.raises(kanesim.EvaluationError, match="mass matrix"):
        m.rhs(0.0, x)
    X = np.zeros((8, 3))
    X[1, 2] = math.nan
    with pytest.raises(kanesim.EvaluationError, match="column 2 "):
        m.rhs_batch(0.0, X)
    X = np.zeros((8, 10_000))
    X[1, [9000, 9500]] = math.nan
    for threads in (1, 2):
        with pytest.raises(kanesim.EvaluationError, match="column 9000 "):
            m.rhs_batch(0.0, X, threads=threads)
    with pytest.raises(kanesim.SimulationError) as info:
        m.simulate(1.0, max_steps=5, set={"q1": 1.0})
    e = info.value
    assert "step limit" in str(e) and isinstance(e, RuntimeError)
    assert 0.0 < e.t < 1.0 and len(e.state) == 8
    assert len(e.partial) >= 1 and e.partial.t[-1] <= e.t
    assert np.array_equal(e.partial["q1"][:1], [1.0])
    with pytest.raises(kanesim.EvaluationError, match="equilibrium"):
        kanesim.load(MODELS / "pendulum.mdl", set={"theta": 1.0}).equilibrium(max_iter=0)


def test_nothing_is_printed_unless_asked(capfd):
    m = kanesim.load(MODELS / "pendulum.mdl")
    m.simulate(1.0)
    kanesim.anfis.train(np.random.default_rng(1).uniform(size=(40, 2)), np.arange(40.0), epochs=2)
    out, err = capfd.readouterr()
    assert out == "" and err == ""
    kanesim.anfis.train(np.random.default_rng(1).uniform(size=(40, 2)), np.arange(40.0), epochs=2, progress=True)
    out, err = capfd.readouterr()
    assert "epoch 2/2" in err


def test_the_interpreter_survives_every_error():
    # one process that hits each error path, then still computes: no crash, no abort
    code = (
        "import kanesim, numpy as np\n"
        "m = kanesim.load('models/pendulum_cart.mdl')\n"
        "for f in (lambda: m.rhs(0, [np.nan]*8), lambda: m.simulate(-1), lambda: m.rhs_batch(0, np.zeros((2, 2))),\n"
        "          lambda: kanesim.Model.from_text('model'), lambda: m.simulate(1, max_steps=2, set={'q1': 1})):\n"
        "    try:\n        f()\n    except Exception as e:\n        print(type(e).__name__)\n"
        "print(m.rhs(0, np.zeros(8))[4])\n"
    )
    root = MODELS.parent
    p = subprocess.run([sys.executable, "-c", code], cwd=root, capture_output=True, text=True, env=os.environ)
    assert p.returncode == 0, p.stderr
    assert p.stdout.split() == ["EvaluationError", "ValueError", "ValueError", "ModelError", "SimulationError", "0.0"]


def test_a_panic_is_a_runtime_error_not_a_crash():
    from kanesim import _native

    for detached in (False, True):
        with pytest.raises(RuntimeError, match="internal error.*a test panic"):
            _native._panic_for_tests(detached=detached)
    assert kanesim.load(MODELS / "pendulum.mdl").rhs(0.0, [0.0, 0.0])[1] == 0.0
