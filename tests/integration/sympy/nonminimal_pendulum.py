"""sympy.physics.mechanics' KanesMethod on the pendulum of models/nonminimal_pendulum.mdl,
the independent reference its speed constraint is checked against.

A particle P of mass m at q1 N.x + q2 N.y, gravity m g along N.x, the rod from the origin
the speed constraint q1 u1 + q2 u2 = 0 with u1 dependent (as the model file says). Reads
{"m": .., "g": .., "states": [[q1, q2, u1, u2], ...]} on stdin and prints, as JSON, the
speed derivatives [u1', u2'] at each state.
"""

import json
import sys

import sympy as sp
from sympy.physics.mechanics import (
    KanesMethod,
    Particle,
    Point,
    ReferenceFrame,
    dynamicsymbols,
)


def equations():
    q1, q2, u1, u2 = dynamicsymbols("q1 q2 u1 u2")
    m, g = sp.symbols("m g")
    n = ReferenceFrame("N")
    origin = Point("O")
    origin.set_vel(n, 0)
    bob = origin.locatenew("P", q1 * n.x + q2 * n.y)
    bob.set_vel(n, u1 * n.x + u2 * n.y)
    kane = KanesMethod(
        n,
        q_ind=[q1, q2],
        u_ind=[u2],
        u_dependent=[u1],
        kd_eqs=[q1.diff() - u1, q2.diff() - u2],
        velocity_constraints=[q1 * u1 + q2 * u2],
    )
    kane.kanes_equations([Particle("bob", bob, m)], [(bob, m * g * n.x)])
    # The full system: kinematical rows, the independent speed's equation and the
    # differentiated constraint, over [q1, q2, u2, u1] (sympy orders u_ind first).
    rhs = kane.mass_matrix_full.LUsolve(kane.forcing_full)
    speeds = {kane.u[k]: k for k in range(2)}
    udot = [rhs[2 + speeds[u1]], rhs[2 + speeds[u2]]]
    return sp.lambdify((q1, q2, u1, u2, m, g), udot, "math")


def main():
    request = json.load(sys.stdin)
    f = equations()
    out = [
        [float(v) for v in f(*state, request["m"], request["g"])]
        for state in request["states"]
    ]
    json.dump(out, sys.stdout)


if __name__ == "__main__":
    main()
