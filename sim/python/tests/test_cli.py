"""The module against the `kanesim` command line on the same models and options:
simulate's CSV, linearize --json, eval, equilibrium --json, modes --json and equations."""

import numpy as np
import pytest

import kanesim
from conftest import MODELS, ROOT, max_rel, read_csv


def compare_csv(result, path, tol=1e-12):
    header, rows = read_csv(path)
    assert header == result.keys()
    table = result.to_numpy()
    assert table.shape == rows.shape
    assert max_rel(table, rows) <= tol


@pytest.mark.parametrize(
    "model, t_end, options, sets",
    [
        ("pendulum.mdl", 3.0, {}, {}),
        ("double_pendulum.mdl", 2.0, {"method": "dopri5", "rtol": 1e-8, "atol": 1e-10}, {"theta1": 0.9}),
        ("calibre3.mdl", 0.2, {"dt_out": 1e-3}, {}),
        ("pendulum.mdl", 1.0, {"method": "rk4", "dt": 1e-3, "dt_out": 0.3}, {"theta": 1.2}),
    ],
)
def test_simulate_equals_the_cli_csv(cli, tmp_path, model, t_end, options, sets):
    out = tmp_path / "run.csv"
    args = ["simulate", f"models/{model}", "--t-end", t_end, "--out", out]
    for k, v in options.items():
        args += [f"--{k.replace('_', '-')}", v]
    for k, v in sets.items():
        args += ["--set", f"{k}={float(v)!r}"]
    cli(*args)
    m = kanesim.load(MODELS / model)
    compare_csv(m.simulate(t_end, set=sets, **options), out)
    # set= lasted one call
    assert np.array_equal(m.initial_state, kanesim.load(MODELS / model).initial_state)


def test_simulate_with_an_input_series_equals_the_cli(cli, tmp_path):
    t = np.linspace(0.0, 1.5, 16)
    y = np.sin(3 * t)
    series = tmp_path / "push.csv"
    series.write_text("t,F\n" + "".join(f"{float(a)!r},{float(b)!r}\n" for a, b in zip(t, y)))
    for interp in ("cubic", "linear"):
        out = tmp_path / f"pushed_{interp}.csv"
        cli("simulate", "models/pendulum_cart.mdl", "--t-end", 1.5, "--input", f"F={series}", "--interp", interp, "--out", out)
        m = kanesim.load(MODELS / "pendulum_cart.mdl")
        compare_csv(m.simulate(1.5, inputs={"F": (t, y)}, interp=interp), out)


def test_simulate_interpreted_equals_the_cli(cli, tmp_path):
    text = (MODELS / "double_pendulum.mdl").read_text() + "\n# not the compiled text\n"
    path = tmp_path / "dp.mdl"
    path.write_text(text)
    out = tmp_path / "dp.csv"
    cli("simulate", path, "--t-end", 1.0, "--out", out)
    m = kanesim.load(path)
    assert m.engine == "interpreted"
    compare_csv(m.simulate(1.0), out)


@pytest.mark.parametrize(
    "model, sets, at",
    [
        ("pendulum_cart.mdl", {"q1": 0.2, "u2": 0.1, "F": 0.5}, "initial"),
        ("pendulum_cart.mdl", {}, "equilibrium"),
        ("double_pendulum.mdl", {"theta1": 0.3}, "equilibrium"),
        ("vision_platform.mdl", {}, "initial"),
        ("whipple_bicycle.mdl", {"v": 5.0}, "initial"),
    ],
)
def test_linearize_equals_the_cli_json(cli, model, sets, at):
    args = ["linearize", f"models/{model}", "--at", at]
    for k, v in sets.items():
        args += ["--set", f"{k}={float(v)!r}"]
    want = cli.json(*args)
    m = kanesim.load(MODELS / model, set=sets)
    with np.errstate(all="ignore"):
        import warnings

        with warnings.catch_warnings():
            warnings.simplefilter("ignore", RuntimeWarning)
            lin = m.linearize(at=at)
    assert (lin.states, lin.inputs, lin.outputs) == (want["states"], want["inputs"], want["outputs"])
    for name in "ABCD":
        got = getattr(lin, name)
        ref = np.array(want[name], dtype=float).reshape(got.shape)
        assert np.array_equal(got, ref), name


def test_linearize_about_a_given_state_equals_the_cli_set(cli):
    x = np.array([0.1, 0.2, -0.1, 0.05, 0.0, 0.3, 0.0, -0.2])
    m = kanesim.load(MODELS / "pendulum_cart.mdl")
    names = m.states
    args = ["linearize", "models/pendulum_cart.mdl"]
    for k, v in zip(names, x):
        args += ["--set", f"{k}={float(v)!r}"]
    want = cli.json(*args)
    with pytest.warns(RuntimeWarning):
        lin = m.linearize(at=x)
    assert np.array_equal(lin.A, np.array(want["A"]))
    assert np.array_equal(lin.x, x)


def test_calibre3_rhs_equals_the_cli_eval(cli):
    m = kanesim.load(MODELS / "calibre3.mdl")
    sets = {"Omega": 120.0, m.coordinates[3]: 0.05, m.speeds[2]: 0.3}
    args = ["eval", "models/calibre3.mdl", "--time", 0.37]
    for k, v in sets.items():
        args += ["--set", f"{k}={float(v)!r}"]
    want = cli.json(*args)
    m.set(sets)
    assert m.engine == "generated"
    assert m.coordinates == want["coordinates"] and m.speeds == want["speeds"]
    x = np.array(want["q"] + want["u"])
    assert np.array_equal(m.initial_state, x)
    dx = m.rhs(0.37, x)
    n = len(want["q"])
    assert max_rel(dx[:n], want["qdot"]) <= 1e-12
    assert max_rel(dx[n:], want["udot"]) <= 1e-12
    assert max_rel(m.mass_matrix(0.37, x), want["mass_matrix"]) <= 1e-12
    assert max_rel(m.forcing(0.37, x), want["forcing"]) <= 1e-12
    assert max_rel(m.output_values(0.37, x), [want["outputs"][k] for k in m.outputs]) <= 1e-12


def test_equilibrium_and_modes_equal_the_cli(cli):
    want = cli.json("equilibrium", "models/double_pendulum.mdl", "--set", "theta1=0.3", "--free", "theta2", "--json")
    m = kanesim.load(MODELS / "double_pendulum.mdl", set={"theta1": 0.3})
    e = m.equilibrium(free=["theta2"])
    assert e.coordinates == want["coordinates"] and e.speeds == want["speeds"]
    assert (e.residual, e.iterations, e.free) == (want["residual"], want["iterations"], want["free"])
    modes = cli.json("modes", "models/pendulum_cart.mdl", "--at", "equilibrium", "--json")["modes"]
    got = kanesim.load(MODELS / "pendulum_cart.mdl").modes(at="equilibrium")
    assert len(got) == len(modes)
    for g, w in zip(got, modes):
        assert [g.eigenvalue.real, g.eigenvalue.imag] == w["eigenvalue"]
        assert (g.frequency_hz, g.natural_frequency_hz, g.damping_ratio, g.rigid) == (
            w["frequency_hz"], w["natural_frequency_hz"], w["damping_ratio"], w["rigid"])
        assert [list(d) for d in g.dominant] == [[d["state"], d["amplitude"]] for d in w["dominant"]]


@pytest.mark.parametrize("fmt", ["markdown", "rust"])
def test_equations_equal_the_cli(cli, fmt, monkeypatch):
    want = cli("equations", "models/rotor_lag.mdl", "--format", fmt, "--set", "Omega=50")
    monkeypatch.chdir(ROOT)
    m = kanesim.load("models/rotor_lag.mdl")
    assert m.equations(format=fmt, set={"Omega": 50}) == want
    assert m.equations(format=fmt) != want
