"""Writes the n-link pendulum on a cart as a kanesim model, `pendulum_cart_N.mdl`, for
each N given: the text `pendulum_cart_source(n)` in codegen/benches/derive.rs builds (the
system of bench/sympy_kane.py), with the model named after its file.

Usage: python3 pendulum_cart_mdl.py OUT_DIR N [N ...]
"""

import os
import sys


def source(n):
    s = [f'model pendulum_cart_{n} "{n}-link pendulum (point masses) on a cart"', ""]
    s.append('param M = 2.0 kg "cart mass"')
    s += [f'param m{k} = 0.5 kg "bob {k} mass"' for k in range(1, n + 1)]
    s += [f'param l{k} = 0.5 m "rod {k} length"' for k in range(1, n + 1)]
    s += ['input F = 0 N "horizontal force on the cart"', ""]
    s += ["body cart {", "  parent N", "  joint prismatic x coord s speed v", "  mass M", "}", ""]
    for k in range(1, n + 1):
        s += [f"body link{k} {{", f"  parent {'cart' if k == 1 else f'link{k - 1}'}"]
        if k > 1:
            s.append(f"  at (0, 0, -l{k - 1})")
        s += [f"  joint revolute y coord q{k} speed u{k}", f"  mass m{k}", f"  cm (0, 0, -l{k})", "}", ""]
    s.append("force push on cart vector (F, 0, 0) in N")
    return "\n".join(s) + "\n"


def main(argv):
    if len(argv) < 3:
        print("usage: pendulum_cart_mdl.py OUT_DIR N [N ...]", file=sys.stderr)
        return 2
    os.makedirs(argv[1], exist_ok=True)
    for a in argv[2:]:
        n = int(a)
        with open(os.path.join(argv[1], f"pendulum_cart_{n}.mdl"), "w") as f:
            f.write(source(n))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
