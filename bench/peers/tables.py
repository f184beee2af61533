"""The peers' tables of BENCHMARKS.md from one bench/run_all.sh run: PyDy's generated C
against kanesim's generated code (C-to-C), PyDy's right-hand side as a user calls it,
and anfis-toolbox against kanesim's ANFIS, side by side with ratios and the checks.

Usage: python3 tables.py OUT_DIR   (reads c_core.jsonl, pydy.jsonl, anfis_peer.json,
anfis.txt, criterion/ and kanesim_ops_sympy_measure.jsonl there)
"""

import json
import os
import re
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
from criterion_medians import fmt_ci, fmt_time, load_criterion  # noqa: E402


def jsonl(path):
    with open(path) as f:
        return [json.loads(line) for line in f if line.strip().startswith("{")]


def main(argv):
    out = argv[1]
    core = {r["n"]: r for r in jsonl(os.path.join(out, "c_core.jsonl"))}
    pydy = {r["n"]: r for r in jsonl(os.path.join(out, "pydy.jsonl"))}
    kops = {r["file"].removesuffix(".txt"): r["ops_sympy_measure"]
            for r in jsonl(os.path.join(out, "kanesim_ops_sympy_measure.jsonl"))}

    print("### PyDy's generated C core against kanesim's generated code (C-to-C)\n")
    print("| n | PyDy C `evaluate()` (M, q′, f) | kanesim `terms` | ratio | PyDy C + dense LU | "
          "kanesim `rhs` (terms + sparse LDLᵀ) | ratio | ops PyDy / kanesim (count_ops) | "
          "kanesim ops per ns (terms) | PyDy ops per ns | largest Δu′, kanesim vs PyDy |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    thr = []
    for n in sorted(core):
        c, p = core[n], pydy.get(n, {})
        ko, po = kops.get(f"pendulum_cart_{n}"), p.get("pydy_c_ops_count_ops")
        thr.append(c["scalar_ops_per_ns"])
        cells = [
            str(n),
            f"{c['pydy_c_terms_ns']:.1f} ns", f"{c['kanesim_terms_ns']:.1f} ns", f"{c['terms_ratio']:.2f}×",
            f"{c['pydy_c_lu_rhs_ns']:.1f} ns", f"{c['kanesim_rhs_ns']:.1f} ns", f"{c['rhs_ratio']:.2f}×",
            f"{po} / {ko}" if (po and ko) else "—",
            f"{ko / c['kanesim_terms_ns']:.2f}" if ko else "—",
            f"{po / c['pydy_c_terms_ns']:.2f}" if po else "—",
            f"{c['max_diff_udot_pydy_kanesim']:.2g}",
        ]
        print("| " + " | ".join(cells) + " |")
    if thr:
        print(f"\nmeasured scalar throughput (8 independent multiply-add chains, per driver run): "
              + ", ".join(f"{t:.2f}" for t in thr) + " operations per ns")

    print("\n### PyDy's right-hand side as a user calls it (Cython, from Python)\n")
    print("| n | PyDy `rhs(x, t, r, p)` | kanesim generated `rhs` (C-to-C run) | ratio | PyDy udot vs reference |")
    print("|---|---|---|---|---|")
    for n in sorted(pydy):
        p, c = pydy[n], core.get(n)
        cells = [str(n), fmt_time(p["pydy_rhs_ns_median"]),
                 f"{c['kanesim_rhs_ns']:.1f} ns" if c else "—",
                 f"{p['pydy_rhs_ns_median'] / c['kanesim_rhs_ns']:.0f}×" if c else "—",
                 f"{p['pydy_rhs_udot_max_err']:.2g}"]
        print("| " + " | ".join(cells) + " |")

    crit = load_criterion(os.path.join(out, "criterion"))
    k = crit.get("anfis_full_run/example4_500_epochs")
    with open(os.path.join(out, "anfis.txt")) as f:
        m = re.search(r"train_rmse (\S+) check_rmse (\S+) best_epoch (\d+) data_checksum (\S+)", f.read())
    with open(os.path.join(out, "anfis_peer.json")) as f:
        a = json.loads(f.read().strip().splitlines()[-1])
    print("\n### anfis-toolbox against kanesim's ANFIS (Jang's Example 4, 500 epochs)\n")
    print("| tool | 500 epochs, wall | CPU | train RMSE | check RMSE | data checksum |")
    print("|---|---|---|---|---|---|")
    if k and m:
        print(f"| kanesim | {fmt_ci(k)} | (one thread) | {float(m[1]):.5f} | {float(m[2]):.5f} "
              f"(best epoch {m[3]}) | {m[4]} |")
    cpu = sorted(a["fit_cpu_s_all"])[len(a["fit_cpu_s_all"]) // 2]
    print(f"| anfis-toolbox {a['anfis_toolbox']} | {a['fit_s_median']:.3g} s (median of {a['repeats']}) | "
          f"{cpu:.3g} s | {a['train_rmse']:.5f} | {a['check_rmse']:.5f} (last epoch) | {a['data_checksum']:.12f} |")
    if k:
        print(f"\nanfis-toolbox / kanesim: {a['fit_s_median'] * 1e9 / k[0]:.1f}×")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
