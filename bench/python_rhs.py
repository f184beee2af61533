"""kanesim from Python against PyDy on the 3-link pendulum on a cart, and calibre3's
simulation from Python against the `kanesim` command line, side by side in one run.

Measures, interleaved repeat by repeat so that the machine's load affects both sides alike:
  * `Model.rhs(t, x)` of models/pendulum_cart.mdl (generated engine) per call, against
    PyDy's Cython right-hand side as a user calls it, `rhs(x, t, r, p)` (the system of
    bench/sympy_kane.py, generated as bench/peers/pydy_peer.py does), at the same random
    point (pydy_peer.point(3)); the two udot must agree to 1e-12;
  * `Model.rhs_batch(t, X)` per state (X: 8 x 100,000 random states), with its default
    threads (every core) and with `threads=1`;
  * `Model.simulate(5.0, dt_out=1e-3)` of models/calibre3.mdl against
    `kanesim simulate models/calibre3.mdl --t-end 5 --dt-out 0.001 --out FILE` (the wall
    time of the whole process, and the time the command reports for its run).
Prints one JSON object; medians over the repeats.

Usage: python python_rhs.py KANESIM_BIN [REPEATS]   (from bench/.venv, with pydy, sympy,
cython and kanesim installed: bench/run_all.sh does it)
"""

import json
import os
import re
import statistics
import subprocess
import sys
import tempfile
import time

import numpy as np

import kanesim

here = os.path.dirname(os.path.abspath(__file__))
root = os.path.dirname(here)
sys.path.insert(0, here)
sys.path.insert(0, os.path.join(here, "peers"))


def pydy_rhs():
    """PyDy's Cython right-hand side of the n = 3 system, and its parameter order."""
    import sympy as sp
    from pydy.codegen.ode_function_generators import generate_ode_function
    from sympy.physics.mechanics import KanesMethod
    from sympy_kane import build

    n = 3
    N, qs, us, kd, particles, loads = build(n)
    kane = KanesMethod(N, q_ind=qs, u_ind=us, kd_eqs=kd)
    kane.kanes_equations(particles, loads)
    M, g, F = sp.symbols("M g F")
    consts = [M, *sp.symbols(f"m1:{n + 1}"), *sp.symbols(f"l1:{n + 1}")]
    return generate_ode_function(
        kane.forcing_full.subs(g, 9.81), qs, us, consts,
        mass_matrix=kane.mass_matrix_full.subs(g, 9.81), specifieds=[F], generator="cython",
    )


def per_call(f, calls):
    t0 = time.perf_counter()
    for _ in range(calls):
        f()
    return (time.perf_counter() - t0) / calls


def cli_simulate(exe, out):
    t0 = time.perf_counter()
    p = subprocess.run([exe, "simulate", "models/calibre3.mdl", "--t-end", "5", "--dt-out", "0.001",
                        "--out", out], cwd=root, capture_output=True, text=True, check=True)
    wall = time.perf_counter() - t0
    reported = float(re.search(r" in ([0-9.]+) s", p.stderr).group(1))
    return wall, reported


def main(argv):
    exe = argv[1]
    repeats = int(argv[2]) if len(argv) > 2 else 11
    from pydy_peer import point

    x, p, f_in = point(3)
    rhs = pydy_rhs()
    r = np.array([f_in])
    cart = kanesim.load(os.path.join(root, "models", "pendulum_cart.mdl"))
    assert cart.engine == "generated"
    names = ["M", "m1", "m2", "m3", "l1", "l2", "l3"]
    cart.set(dict(zip(names, map(float, p))) | {"F": f_in})
    ours = cart.rhs(0.0, x)
    theirs = rhs(x, 0.0, r, p)
    agree = float(np.max(np.abs(ours - theirs)))
    assert agree < 1e-12, agree

    X = np.random.default_rng(5).uniform(-1.0, 1.0, (8, 100_000))
    c3 = kanesim.load(os.path.join(root, "models", "calibre3.mdl"))
    assert c3.engine == "generated"
    samples = {k: [] for k in ("pydy_rhs", "kanesim_rhs", "kanesim_rhs_batch_per_state",
                                "kanesim_rhs_batch_one_thread_per_state",
                                "python_simulate", "cli_simulate_wall", "cli_simulate_reported")}
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "c3.csv")
        for _ in range(repeats):
            samples["pydy_rhs"].append(per_call(lambda: rhs(x, 0.0, r, p), 20_000))
            samples["kanesim_rhs"].append(per_call(lambda: cart.rhs(0.0, x), 20_000))
            t0 = time.perf_counter()
            cart.rhs_batch(0.0, X)
            samples["kanesim_rhs_batch_per_state"].append((time.perf_counter() - t0) / X.shape[1])
            t0 = time.perf_counter()
            cart.rhs_batch(0.0, X, threads=1)
            samples["kanesim_rhs_batch_one_thread_per_state"].append((time.perf_counter() - t0) / X.shape[1])
            t0 = time.perf_counter()
            res = c3.simulate(5.0, dt_out=1e-3)
            samples["python_simulate"].append(time.perf_counter() - t0)
            wall, reported = cli_simulate(exe, out)
            samples["cli_simulate_wall"].append(wall)
            samples["cli_simulate_reported"].append(reported)
        # the two runs are the same run
        cli_rows = np.loadtxt(out, delimiter=",", skiprows=1)
        same = float(np.max(np.abs(res.to_numpy() - cli_rows)))
    med = {k: statistics.median(v) for k, v in samples.items()}
    doc = {
        "repeats": repeats,
        "pydy_rhs_us": med["pydy_rhs"] * 1e6,
        "kanesim_rhs_us": med["kanesim_rhs"] * 1e6,
        "rhs_speedup": med["pydy_rhs"] / med["kanesim_rhs"],
        "kanesim_rhs_batch_ns_per_state": med["kanesim_rhs_batch_per_state"] * 1e9,
        "rhs_batch_speedup_per_state": med["pydy_rhs"] / med["kanesim_rhs_batch_per_state"],
        "kanesim_rhs_batch_one_thread_ns_per_state": med["kanesim_rhs_batch_one_thread_per_state"] * 1e9,
        "rhs_batch_one_thread_speedup_per_state": med["pydy_rhs"] / med["kanesim_rhs_batch_one_thread_per_state"],
        "cores": os.cpu_count(),
        "udot_max_diff_vs_pydy": agree,
        "python_simulate_s": med["python_simulate"],
        "cli_simulate_wall_s": med["cli_simulate_wall"],
        "cli_simulate_reported_s": med["cli_simulate_reported"],
        "python_over_cli_wall": med["python_simulate"] / med["cli_simulate_wall"],
        "python_over_cli_reported": med["python_simulate"] / med["cli_simulate_reported"],
        "simulate_max_diff_vs_cli_csv": same,
        "samples": {k: [round(s, 12) for s in v] for k, v in samples.items()},
    }
    print(json.dumps(doc, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
