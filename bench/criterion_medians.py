"""Turns one run's criterion results (plus the sympy figures and the op counts the
derive bench prints) into the Markdown tables of BENCHMARKS.md.

Usage:
  python3 bench/criterion_medians.py --criterion DIR [--sympy FILE.jsonl] [--derive-log FILE]

  DIR          criterion's output folder: $CARGO_TARGET_DIR/criterion
  FILE.jsonl   the lines bench/run_sympy.sh printed (one JSON object per link count)
  --derive-log the stdout of `cargo bench -p codegen --bench derive` (its op-count table)
  --kanesim-sympy-ops  the lines of bench/count_kanesim_ops.py (kanesim's CSE'd M and f
               counted with sympy's count_ops)

Every time is criterion's median over the samples of the last run ("new" estimates), with
the 95 % confidence interval of that median. Standard library only.
"""

import argparse
import json
import os
import re
import sys


def load_criterion(root):
    """{full_id: (median_ns, lo_ns, hi_ns)} for every benchmark under root."""
    out = {}
    for dirpath, _dirs, files in os.walk(root):
        if os.path.basename(dirpath) != "new" or "estimates.json" not in files:
            continue
        with open(os.path.join(dirpath, "benchmark.json")) as f:
            meta = json.load(f)
        with open(os.path.join(dirpath, "estimates.json")) as f:
            est = json.load(f)["median"]
        ci = est["confidence_interval"]
        out[meta["full_id"]] = (est["point_estimate"], ci["lower_bound"], ci["upper_bound"])
    return out


def fmt_time(ns):
    """A time in the unit that keeps 3 significant figures readable."""
    for unit, scale in (("s", 1e9), ("ms", 1e6), ("µs", 1e3)):
        if ns >= scale:
            return f"{ns / scale:.3g} {unit}"
    return f"{ns:.3g} ns"


def fmt_ci(t):
    med, lo, hi = t
    return f"{fmt_time(med)} ({fmt_time(lo)}–{fmt_time(hi)})"


def load_sympy(path):
    rows = {}
    if path:
        with open(path) as f:
            for line in f:
                line = line.strip()
                if line.startswith("{"):
                    r = json.loads(line)
                    rows[r["n"]] = r
    return rows


def load_counts(path):
    """{name: (dag, cse, defs, tree, zero entries of M)} and the exponent line from the derive bench log."""
    counts, exponent = {}, None
    if not path:
        return counts, exponent
    pat = re.compile(r"^(pendulum_cart \d+|calibre3)\s+(\d+)\s+(\d+)\s+(\d+)\s+(\d+)\s+(\d+)\s+(\d+)(?:\s+(\d+))?\s*$")
    with open(path) as f:
        for line in f:
            m = pat.match(line)
            if m:
                counts[m.group(1)] = tuple(int(m.group(i)) for i in range(3, 8))
            elif line.startswith("fitted exponent"):
                exponent = line.strip()
    return counts, exponent


def load_kanesim_sympy_ops(path):
    """{file stem: ops} from count_kanesim_ops.py's output."""
    ops = {}
    if path:
        with open(path) as f:
            for line in f:
                line = line.strip()
                if line.startswith("{"):
                    r = json.loads(line)
                    ops[r["file"].removesuffix(".txt")] = r["ops_sympy_measure"]
    return ops


def derive_table(crit, sympy, counts, kops):
    print("| system | speeds | kanesim derive | kanesim derive + CSE | kanesim ops (own count) | "
          "kanesim ops (count_ops) | sympy kanes_equations | sympy cse | sympy ops (count_ops) | "
          "derive speed-up | ops kanesim / sympy |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for n in (1, 2, 4, 8, 16, 32):
        d = crit.get(f"derive/pendulum_cart/{n}")
        dc = crit.get(f"derive_cse/pendulum_cart/{n}")
        c = counts.get(f"pendulum_cart {n}")
        s = sympy.get(n)
        k = kops.get(f"pendulum_cart_{n}")
        cells = [
            f"pendulum on a cart, n = {n}",
            str(n + 1),
            fmt_ci(d) if d else "—",
            fmt_ci(dc) if dc else "—",
            str(c[1]) if c else "—",
            str(k) if k is not None else "—",
            f"{s['kane_s']:.3g} s" if s else "capped / not run",
            f"{s['cse_s']:.3g} s" if s else "—",
            str(s["ops_cse"]) if s else "—",
            f"{s['kane_s'] * 1e9 / d[0]:.0f}×" if (s and d) else "—",
            f"{k / s['ops_cse']:.2f}" if (s and k is not None) else "—",
        ]
        print("| " + " | ".join(cells) + " |")
    d = crit.get("derive/calibre3")
    dc = crit.get("derive_cse/calibre3")
    c = counts.get("calibre3")
    k = kops.get("calibre3")
    cells = ["calibre3", "14", fmt_ci(d) if d else "—", fmt_ci(dc) if dc else "—",
             str(c[1]) if c else "—", str(k) if k is not None else "—", "—", "—", "—", "—", "—"]
    print("| " + " | ".join(cells) + " |")


def rhs_table(crit):
    names = sorted({k.split("/")[2] for k in crit if k.startswith("rhs/")})
    print("| model | generated rhs | of which M, f, q' (no solve) | interpreted rhs | interpreted / generated |")
    print("|---|---|---|---|---|")
    for name in names:
        g = crit.get(f"rhs/generated/{name}")
        t = crit.get(f"rhs/generated_terms_only/{name}")
        i = crit.get(f"rhs/interpreted/{name}")
        ratio = f"{i[0] / g[0]:.1f}" if (g and i) else "—"
        cells = [name, fmt_ci(g) if g else "—", fmt_ci(t) if t else "—", fmt_ci(i) if i else "—", ratio]
        print("| " + " | ".join(cells) + " |")


def solve_table(crit):
    labels = sorted({k.split("/")[2] for k in crit if k.startswith("solve/")},
                    key=lambda x: (int(x.split("x")[0]), x))
    print("| matrix | emitted straight-line LDLᵀ | plan executed (interpreter) | dense LDLᵀ, const size "
          "| dense LDLᵀ, run-time size | nalgebra Cholesky | dense const / emitted |")
    print("|---|---|---|---|---|---|---|")
    for s in labels:
        e, p, d, r, n = (crit.get(f"solve/{k}/{s}") for k in
                         ("emitted", "plan_executed", "dense_ldlt", "dense_runtime", "nalgebra_cholesky"))
        ratio = f"{d[0] / e[0]:.2f}" if (d and e) else "—"
        cells = [s] + [fmt_ci(x) if x else "—" for x in (e, p, d, r, n)] + [ratio]
        print("| " + " | ".join(cells) + " |")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--criterion", required=True)
    ap.add_argument("--sympy")
    ap.add_argument("--derive-log")
    ap.add_argument("--kanesim-sympy-ops")
    a = ap.parse_args()
    if not os.path.isdir(a.criterion):
        print(f"no criterion folder at {a.criterion}", file=sys.stderr)
        return 2
    crit = load_criterion(a.criterion)
    counts, exponent = load_counts(a.derive_log)
    print("### Derivation\n")
    derive_table(crit, load_sympy(a.sympy), counts, load_kanesim_sympy_ops(a.kanesim_sympy_ops))
    print("\nOperation counts by kanesim's own measure (DAG / after CSE / as trees, zero entries of M):\n")
    print("| system | ops over the DAG | ops after CSE | CSE definitions | ops as trees | zero entries of M |")
    print("|---|---|---|---|---|---|")
    for name, c in counts.items():
        print(f"| {name} | {c[0]} | {c[1]} | {c[2]} | {c[3]} | {c[4]} |")
    if exponent:
        print(f"\n{exponent}")
    print("\n### Right-hand side\n")
    rhs_table(crit)
    print("\n### Simulation (calibre3, 5 s, samples every 1 ms)\n")
    print("| run | wall time |")
    print("|---|---|")
    for k in sorted(x for x in crit if x.startswith("simulate/")):
        print(f"| {k.split('/', 1)[1]} | {fmt_ci(crit[k])} |")
    print("\n### Solve of M u' = f\n")
    solve_table(crit)
    return 0


if __name__ == "__main__":
    sys.exit(main())
