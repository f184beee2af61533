"""The worked example of docs/PYTHON.md runs, and gives the values its comments state."""

import math
import re

import numpy as np
import pytest

import kanesim
from conftest import ROOT


def test_the_worked_example_runs_and_says_true(monkeypatch):
    text = (ROOT / "docs" / "PYTHON.md").read_text()
    blocks = re.findall(r"```python\n(.*?)```", text, re.S)
    assert len(blocks) == 2
    monkeypatch.chdir(ROOT)
    scope = {}
    exec(blocks[0], scope)
    m, r, lin, X = scope["m"], scope["r"], scope["lin"], scope["X"]
    assert m.engine == "generated" and m.parameters == {"m": 1.0, "l": 1.0, "g": 9.81}
    assert (m.states, m.inputs, m.outputs) == (["theta", "omega"], [], ["x_bob", "z_bob", "energy"])
    assert np.allclose(m.rhs(0.0, [0.4, -0.3]), [-0.3, -9.81 * math.sin(0.4)], rtol=1e-15)
    assert np.array_equal(m.mass_matrix(0.0, [0.4, -0.3]), [[1.0]])
    assert r.keys() == ["t", "theta", "omega", "x_bob", "z_bob", "energy"] and r["theta"][0] == 1.2
    assert np.allclose(lin.A, [[0, 1], [-9.81, 0]], atol=1e-12)
    f = m.modes(at="equilibrium")[0].frequency_hz
    assert round(f, 4) == 0.4985 and abs(f - math.sqrt(9.81) / (2 * math.pi)) < 1e-12
    assert scope["cart"].rhs_batch(0.0, X, inputs={"F": 0.7}).shape == (8, 100_000)
    with pytest.raises(kanesim.ModelError) as info:
        exec(blocks[1].replace("except kanesim.ModelError", "except ZeroDivisionError"), {"kanesim": kanesim})
    e = info.value
    assert (e.line, e.column, e.message) == (2, 13, "unknown unit `furlongs`")
    assert str(e).startswith("error: unknown unit `furlongs`\n  --> bad.mdl:2:13")
