"""sympy.physics.mechanics on the benchmark bicycle of models/whipple_bicycle.mdl, for the
operation counts BENCHMARKS.md sets beside kanesim's.

The system is the model's, built the same way: coordinates x, y (rear contact), psi
(yaw), phi (lean), theta (rear frame pitch, dependent through the front contact's
height), theta_R, delta (steer), theta_F; each speed the rate of its coordinate; z down,
gravity along +z; the rear wheel's no-slip constraints and the front wheel's written as
the velocity of the material point at each contact along N.x and N.y, the contact found
as R w / |w| with w the part of N.z in the wheel's plane. The dependent speeds are those
of the model (u_x, u_y, u_F, u_psi, and u_theta through the time derivative of the height
constraint); lean, rear wheel and steer rates are independent.

KanesMethod (sympy 1.14) gives the dynamical equations of the independent speeds stacked
on the time derivatives of the velocity constraints, an 8 x 8 system in every speed's
derivative, as kanesim's generated right-hand side is (there the symmetric system of the
equations document). The JSON line:
  kane_s      KanesMethod(...) plus kanes_equations(...), wall time;
  equations   the size of the system;
  cse_s       sympy.cse over every entry of the mass matrix (sympy's is not symmetric;
              kanesim's is, and its count is of the entries on and above the diagonal)
              and the forcing;
  ops_cse     count_ops summed over the cse replacements and the reduced expressions.

With `--check EVAL.json...` (each the output of `kanesim eval models/whipple_bicycle.mdl
--set ...`, a state on the constraints: `q`, `u`, `udot`), it also solves sympy's
equations at each state with the benchmark's parameters and prints the largest
difference from kanesim's speed derivatives, `udot_max_difference`: an independent check
of the derived bicycle away from its linearisation (tests/integration/bicycle.rs runs it).

Usage: python bench/sympy_bicycle.py [--check EVAL.json ...]
"""

import json
import sys
import time

import sympy as sp
from sympy.physics.mechanics import (
    KanesMethod,
    Point,
    ReferenceFrame,
    RigidBody,
    dynamicsymbols,
    inertia,
)


def contact(centre, wheel_frame, radius, n):
    """The contact point of a wheel: R w / |w| from its centre, w = n - (n.a) a."""
    a = wheel_frame.y
    w = n - n.dot(a) * a
    return centre.locatenew(centre.name + "_contact", radius * w / sp.sqrt(w.dot(w)))


def build():
    q = dynamicsymbols("x y psi phi theta thR delta thF")
    u = dynamicsymbols("u_x u_y u_psi u_phi u_theta u_R u_delta u_F")
    x, y, psi, phi, theta, th_r, delta, th_f = q
    names = "w c lam g rR mR IRxx IRyy xB zB mB IBxx IByy IBzz IBxz xH zH mH IHxx IHyy IHzz IHxz rF mF IFxx IFyy"
    (w_, c, lam, g, r_r, m_r, i_rxx, i_ryy, x_b, z_b, m_b, i_bxx, i_byy, i_bzz, i_bxz, x_h, z_h,
     m_h, i_hxx, i_hyy, i_hzz, i_hxz, r_f, m_f, i_fxx, i_fyy) = sp.symbols(names)

    N = ReferenceFrame("N")
    O = Point("O")
    O.set_vel(N, 0)
    A = N.orientnew("A", "Axis", [psi, N.z])
    L = A.orientnew("L", "Axis", [phi, A.x])
    C = L.orientnew("C", "Axis", [theta, L.y])
    R = C.orientnew("R", "Axis", [th_r, C.y])
    H0 = C.orientnew("H0", "Axis", [lam, C.y])
    H = H0.orientnew("H", "Axis", [delta, H0.z])
    F = H.orientnew("F", "Axis", [th_f, H.y])
    # The front frame's inertia is given in the paper's axes, which turn with the steer:
    # a frame fixed in H that is C at zero steer.
    Hp = H.orientnew("Hp", "Axis", [-lam, H.y])
    kin = [qi.diff() - ui for qi, ui in zip(q, u)]
    # Angular velocities written in the speeds.
    A.set_ang_vel(N, u[2] * N.z)
    L.set_ang_vel(A, u[3] * A.x)
    C.set_ang_vel(L, u[4] * L.y)
    R.set_ang_vel(C, u[5] * C.y)
    H.set_ang_vel(H0, u[6] * H0.z)
    F.set_ang_vel(H, u[7] * H.y)

    P = O.locatenew("P", x * N.x + y * N.y)
    P.set_vel(N, u[0] * N.x + u[1] * N.y)
    r_centre = P.locatenew("r_centre", -r_r * L.z)
    r_centre.v2pt_theory(P, N, L)
    b_cm = r_centre.locatenew("b_cm", x_b * C.x + (z_b + r_r) * C.z)
    b_cm.v2pt_theory(r_centre, N, C)
    steer = r_centre.locatenew("steer", (w_ + c) * C.x + r_r * C.z)
    steer.v2pt_theory(r_centre, N, C)
    hx, hz = x_h - w_ - c, z_h
    # The paper's offsets are in C's axes at zero steer: in Hp's, they turn with H.
    h_cm = steer.locatenew("h_cm", hx * Hp.x + hz * Hp.z)
    h_cm.v2pt_theory(steer, N, H)
    f_centre = steer.locatenew("f_centre", -c * Hp.x - r_f * Hp.z)
    f_centre.v2pt_theory(steer, N, H)
    rear_contact_v = r_centre.vel(N) + R.ang_vel_in(N).cross(r_r * L.z)
    front = contact(f_centre, F, r_f, N.z)
    front_contact_v = f_centre.vel(N) + F.ang_vel_in(N).cross(front.pos_from(f_centre))
    height = front.pos_from(O).dot(N.z)
    height_rate = height.diff(dynamicsymbols._t).subs({qi.diff(): ui for qi, ui in zip(q, u)})
    velocity_constraints = [
        rear_contact_v.dot(N.x),
        rear_contact_v.dot(N.y),
        front_contact_v.dot(N.x),
        front_contact_v.dot(N.y),
        height_rate,
    ]

    bodies = [
        RigidBody("B", b_cm, C, m_b, (inertia(C, i_bxx, i_byy, i_bzz, 0, 0, i_bxz), b_cm)),
        RigidBody("Rw", r_centre, R, m_r, (inertia(R, i_rxx, i_ryy, i_rxx), r_centre)),
        RigidBody("H", h_cm, H, m_h, (inertia(Hp, i_hxx, i_hyy, i_hzz, 0, 0, i_hxz), h_cm)),
        RigidBody("Fw", f_centre, F, m_f, (inertia(F, i_fxx, i_fyy, i_fxx), f_centre)),
    ]
    loads = [(b.masscenter, b.mass * g * N.z) for b in bodies]
    km = KanesMethod(
        N,
        q_ind=[x, y, psi, phi, th_r, delta, th_f],
        u_ind=[u[3], u[5], u[6]],
        kd_eqs=kin,
        q_dependent=[theta],
        configuration_constraints=[height],
        u_dependent=[u[0], u[1], u[7], u[2], u[4]],
        velocity_constraints=velocity_constraints,
    )
    return km, bodies, loads, q, u


#: Table 1 of the benchmark, in the order of the parameter symbols above.
TABLE_1 = {
    "w": 1.02, "c": 0.08, "lam": sp.pi / 10, "g": 9.81, "rR": 0.3, "mR": 2.0,
    "IRxx": 0.0603, "IRyy": 0.12, "xB": 0.3, "zB": -0.9, "mB": 85.0, "IBxx": 9.2,
    "IByy": 11.0, "IBzz": 2.8, "IBxz": 2.4, "xH": 0.9, "zH": -0.7, "mH": 4.0,
    "IHxx": 0.05892, "IHyy": 0.06, "IHzz": 0.00708, "IHxz": -0.00756, "rF": 0.35,
    "mF": 3.0, "IFxx": 0.1405, "IFyy": 0.28,
}


def check(km, q, u, paths):
    """The largest difference of sympy's u' from kanesim's at the states of `paths`."""
    params = [sp.Symbol(k) for k in TABLE_1]
    args = params + list(q) + list(u)
    n = km.mass_matrix.shape[0]
    evaluate = sp.lambdify(args, [km.mass_matrix, km.forcing], modules="mpmath", cse=True)
    # KanesMethod orders the speeds independent first, then dependent.
    order = [3, 5, 6, 0, 1, 7, 2, 4]
    worst = 0.0
    for path in paths:
        with open(path) as f:
            want = json.load(f)
        values = [float(v) for v in TABLE_1.values()] + want["q"] + want["u"]
        m, f = evaluate(*values)
        udot = sp.Matrix(n, n, lambda i, j: m[i, j]).LUsolve(sp.Matrix(f))
        got = {k: float(udot[i]) for i, k in enumerate(order)}
        worst = max(worst, max(abs(got[k] - want["udot"][k]) for k in range(8)))
    return worst


def main():
    km, bodies, loads, q, u = build()
    t0 = time.perf_counter()
    km.kanes_equations(bodies, loads)
    kane_s = time.perf_counter() - t0
    m, f = km.mass_matrix, km.forcing
    n = m.shape[0]
    exprs = [m[i, j] for i in range(n) for j in range(n)] + list(f)
    t0 = time.perf_counter()
    reps, reduced = sp.cse(exprs)
    cse_s = time.perf_counter() - t0
    ops = sum(sp.count_ops(e) for _, e in reps) + sum(sp.count_ops(e) for e in reduced)
    line = {
        "system": "whipple_bicycle",
        "equations": n,
        "kane_s": round(kane_s, 3),
        "cse_s": round(cse_s, 3),
        "ops_cse": int(ops),
    }
    if len(sys.argv) >= 3 and sys.argv[1] == "--check":
        line["udot_max_difference"] = check(km, q, u, sys.argv[2:])
    print(json.dumps(line))


if __name__ == "__main__":
    main()
