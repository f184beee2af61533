"""Against closed forms: the pendulum's exact large-angle motion (Jacobi's elliptic
functions, computed here by the arithmetic-geometric mean), its energy, and its linear
model and modes."""

import math

import numpy as np
import pytest

import kanesim
from conftest import MODELS


def sn(u, m):
    """Jacobi's sn(u | m) by the arithmetic-geometric mean (Abramowitz & Stegun 16.4.3)."""
    a, b, c = [1.0], math.sqrt(1.0 - m), [math.sqrt(m)]
    while abs(c[-1]) > 1e-17:
        a_prev = a[-1]
        a.append((a_prev + b) / 2.0)
        c.append((a_prev - b) / 2.0)
        b = math.sqrt(a_prev * b)
        if len(a) > 40:
            break
    n = len(a) - 1
    phi = 2.0**n * a[n] * u
    for k in range(n, 0, -1):
        phi = (phi + math.asin(c[k] / a[k] * math.sin(phi))) / 2.0
    return math.sin(phi)


def quarter_period(m):
    """K(m) = pi / (2 AGM(1, sqrt(1 - m)))."""
    a, b = 1.0, math.sqrt(1.0 - m)
    for _ in range(40):
        a, b = (a + b) / 2.0, math.sqrt(a * b)
    return math.pi / (2.0 * a)


@pytest.mark.parametrize("theta0", [math.radians(10), 1.2, 2.5])
def test_pendulum_follows_the_closed_form(theta0):
    m = kanesim.load(MODELS / "pendulum.mdl", set={"theta": theta0, "l": 0.7, "g": 9.81})
    assert m.engine == "generated"
    w0 = math.sqrt(9.81 / 0.7)
    k = math.sin(theta0 / 2.0)
    r = m.simulate(6.0, dt_out=0.01, rtol=1e-12, atol=1e-14)
    exact = np.array([2.0 * math.asin(k * sn(quarter_period(k * k) - w0 * t, k * k)) for t in r.t])
    assert np.max(np.abs(r["theta"] - exact)) < 1e-8
    # release from rest: the first zero crossing is a quarter period, K(k^2) / w0
    th = r["theta"]
    i = int(np.argmax(th < 0))
    t_cross = r.t[i - 1] - th[i - 1] * (r.t[i] - r.t[i - 1]) / (th[i] - th[i - 1])
    assert abs(t_cross - quarter_period(k * k) / w0) < 1e-5
    e = r["energy"]
    assert np.max(np.abs(e - e[0])) < 1e-9 * abs(e[0])
    assert np.allclose(r["x_bob"], -0.7 * np.sin(th), rtol=0, atol=1e-14)


def test_pendulum_rhs_mass_matrix_and_forcing():
    m = kanesim.load(MODELS / "pendulum.mdl", set={"m": 2.0, "l": 1.5})
    x = np.array([0.4, -0.3])
    assert np.allclose(m.rhs(0.0, x), [-0.3, -(9.81 / 1.5) * math.sin(0.4)], rtol=1e-15, atol=0)
    assert np.allclose(m.mass_matrix(0.0, x), [[2.0 * 1.5**2]], rtol=1e-15)
    assert np.allclose(m.forcing(0.0, x), [-2.0 * 9.81 * 1.5 * math.sin(0.4)], rtol=1e-15)
    # the interpreter derives the same equations
    text = (MODELS / "pendulum.mdl").read_text() + "\n# edited\n"
    mi = kanesim.Model.from_text(text, set={"m": 2.0, "l": 1.5})
    assert mi.engine == "interpreted"
    assert np.max(np.abs(mi.rhs(0.0, x) - m.rhs(0.0, x))) < 1e-14


def test_pendulum_linear_model_and_modes():
    m = kanesim.load(MODELS / "pendulum.mdl", set={"l": 2.0})
    lin = m.linearize(at="equilibrium")
    assert lin.states == ["theta", "omega"] and lin.inputs == [] and lin.outputs == m.outputs
    assert np.allclose(lin.A, [[0.0, 1.0], [-9.81 / 2.0, 0.0]], atol=1e-12)
    assert lin.B.shape == (2, 0) and lin.D.shape == (3, 0)
    # y = (x_bob, z_bob, energy) about the bottom: dx_bob/dtheta = -l
    assert abs(lin.C[0, 0] + 2.0) < 1e-12
    (mode,) = m.modes(at="equilibrium")
    assert abs(mode.frequency_hz - math.sqrt(9.81 / 2.0) / (2 * math.pi)) < 1e-12
    assert abs(mode.eigenvalue.imag - math.sqrt(9.81 / 2.0)) < 1e-12
    assert mode.damping_ratio == pytest.approx(0.0, abs=1e-12) and not mode.rigid
    eq = m.equilibrium()
    assert abs(eq.coordinates["theta"]) < 1e-12 and eq.residual < 1e-9
    # about the released state (10 deg) the model is not in equilibrium: a warning says so
    with pytest.warns(RuntimeWarning, match="not an equilibrium"):
        m.linearize()


def test_cart_conserves_momentum_and_batch_equals_loop():
    m = kanesim.load(MODELS / "pendulum_cart.mdl", set={"q1": 0.3, "q2": -0.2, "u3": 0.5})
    r = m.simulate(2.0, dt_out=0.05, rtol=1e-12, atol=1e-14)
    p = r["p_x"]
    assert np.max(np.abs(p - p[0])) < 1e-10
    rng = np.random.default_rng(7)
    N = 10_000  # above 2 x 4096 columns: split over two threads where there are two cores
    X = rng.uniform(-1, 1, (len(m.states), N))
    t = rng.uniform(0, 1, N)
    got = m.rhs_batch(t, X, inputs={"F": 0.7})
    loop = np.column_stack([m.rhs(t[j], X[:, j], inputs={"F": 0.7}) for j in range(N)])
    assert got.shape == X.shape
    assert np.array_equal(got, loop)
    for threads in (1, 2, 3):
        assert np.array_equal(m.rhs_batch(t, X, inputs={"F": 0.7}, threads=threads), loop)
    interp = kanesim.Model.from_text(m.source + "# edited\n", set={"q1": 0.3, "q2": -0.2, "u3": 0.5})
    assert interp.engine == "interpreted"
    assert np.max(np.abs(interp.rhs_batch(t, X, inputs={"F": 0.7}) - loop)) < 1e-12
    # the input override lasted one call
    assert m.input_values["F"] == 0.0
    assert np.array_equal(m.rhs_batch(0.25, X[:, :3]), np.column_stack([m.rhs(0.25, X[:, j]) for j in range(3)]))
    # a strided (non-contiguous) X and a list x give the same numbers
    Xf = np.asfortranarray(X)
    with pytest.raises(ValueError, match="threads"):
        m.rhs_batch(0.0, X, threads=0)
    assert np.array_equal(m.rhs_batch(t, Xf, inputs={"F": 0.7}), got)
    assert np.array_equal(m.rhs(0.0, list(X[:, 0])), m.rhs(0.0, X[:, 0]))


def test_constant_force_accelerates_the_centre_of_mass():
    m = kanesim.load(MODELS / "pendulum_cart.mdl", set={"F": 2.0})
    r = m.simulate(1.0, dt_out=0.1, rtol=1e-12, atol=1e-14)
    # p_x(t) = F t from rest
    assert np.allclose(r["p_x"], 2.0 * r.t, rtol=0, atol=1e-10)


def test_a_constrained_model_starts_on_its_constraints_and_set_keeps_it_there():
    """The rolling disc's contact moves at r u_phi along its heading (u_x, u_y are
    dependent): the initial state is put on the constraints at load and after `set`, as
    the command line's is."""
    m = kanesim.load(MODELS / "rolling_disc.mdl", set={"psi": 0.5, "u_phi": 3.0})
    x = m.initial_state
    r = 0.3
    assert x[5] == pytest.approx(r * 3.0 * math.cos(0.5), abs=1e-14)
    assert x[6] == pytest.approx(r * 3.0 * math.sin(0.5), abs=1e-14)
    b = kanesim.load(MODELS / "whipple_bicycle.mdl", set={"v": 4.0})
    names = b.states
    assert b.initial_state[names.index("u_x")] == pytest.approx(4.0, abs=1e-12)
    assert b.initial_state[names.index("u_F")] == pytest.approx(-4.0 / 0.35, abs=1e-12)
