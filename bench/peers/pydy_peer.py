"""PyDy on the n-link pendulum on a cart (the system of bench/sympy_kane.py): writes
PyDy's generated C for M, f and q' (`pydy_pc_N.c`/`.h`, PyDy's `CMatrixGenerator`, the
C that its Cython right-hand side wraps), the test point and PyDy's own udot there
(`point_N.h`, for bench/peers/c_core.c), and times PyDy's right-hand side as a user calls
it (`generate_ode_function(..., generator='cython')`, then `rhs(x, t, r, p)`).

Usage: python pydy_peer.py OUT_DIR N [N ...]    (one JSON line per N on stdout)
"""

import json
import os
import sys
import time

import numpy as np
import pydy
import sympy as sp
from pydy.codegen.c_code import CMatrixGenerator
from pydy.codegen.ode_function_generators import generate_ode_function
from sympy.physics.mechanics import KanesMethod

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
from sympy_kane import build  # noqa: E402  (the same system as the sympy comparison)

G = 9.81


def point(n):
    """The test state and parameters: kanesim's order (s, q1..qn, v, u1..un), (M, m.., l..)."""
    rng = np.random.default_rng(20261217 + n)
    x = rng.uniform(-1.0, 1.0, 2 * (n + 1))
    p = np.concatenate([[2.0], rng.uniform(0.3, 0.7, n), rng.uniform(0.3, 0.7, n)])
    f_in = 0.7
    return x, p, f_in


def c_array(name, v):
    return f"static const double {name}[{len(v)}] = {{" + ", ".join(f"{x:.17g}" for x in v) + "};\n"


def measure(out, n, calls):
    N, qs, us, kd, particles, loads = build(n)
    kane = KanesMethod(N, q_ind=qs, u_ind=us, kd_eqs=kd)
    kane.kanes_equations(particles, loads)
    M, g, F = sp.symbols("M g F")
    m = sp.symbols(f"m1:{n + 1}")
    l = sp.symbols(f"l1:{n + 1}")
    consts = [M, *m, *l]
    mass = kane.mass_matrix.subs(g, G)
    forcing = kane.forcing.subs(g, G)
    qdot = sp.Matrix(us)  # the kinematical equations q' = u

    gen = CMatrixGenerator([consts, qs, us, [F]], [mass, qdot, forcing])
    gen.write(f"pydy_pc_{n}", path=out)
    ops = int(sum(sp.count_ops(e) for _, e in gen.subexprs) + sum(sp.count_ops(e) for e in gen.simplified_matrices))

    x, p, f_in = point(n)
    subs = dict(zip(consts, p)) | dict(zip(qs + us, x)) | {F: f_in}
    mm = np.array(mass.subs(subs).evalf(30), dtype=float)
    ff = np.array(forcing.subs(subs).evalf(30), dtype=float).ravel()
    udot = np.linalg.solve(mm, ff)
    with open(os.path.join(out, f"point_{n}.h"), "w") as f:
        f.write(f"/* The test point of the C-to-C benchmark at n = {n} (bench/peers/pydy_peer.py). */\n")
        f.write(f"#define N_SPEEDS {n + 1}\n#define N_PARAMS {2 * n + 1}\n")
        f.write(c_array("POINT_X", x) + c_array("POINT_P", p) + c_array("POINT_F", [f_in]))
        f.write(c_array("POINT_UDOT", udot))

    rhs = generate_ode_function(
        kane.forcing_full.subs(g, G), qs, us, consts, mass_matrix=kane.mass_matrix_full.subs(g, G),
        specifieds=[F], generator="cython",
    )
    r = np.array([f_in])
    got = rhs(x, 0.0, r, p)
    err = float(np.max(np.abs(got[n + 1:] - udot)))
    best = []
    for _ in range(5):
        t0 = time.perf_counter()
        for _ in range(calls):
            rhs(x, 0.0, r, p)
        best.append((time.perf_counter() - t0) / calls)
    return {
        "n": n,
        "pydy": pydy.__version__,
        "sympy": sp.__version__,
        "pydy_rhs_ns_median": float(np.median(best)) * 1e9,
        "pydy_rhs_repeats": len(best),
        "pydy_rhs_calls_per_repeat": calls,
        "pydy_rhs_udot_max_err": err,
        "pydy_c_ops_count_ops": ops,
    }


def main(argv):
    if len(argv) < 3:
        print("usage: pydy_peer.py OUT_DIR N [N ...]", file=sys.stderr)
        return 2
    os.makedirs(argv[1], exist_ok=True)
    for a in argv[2:]:
        print(json.dumps(measure(argv[1], int(a), 20000)), flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
