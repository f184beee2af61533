"""The FMU tests' client: FMPy reads, validates and simulates an FMU made by `kanesim fmu`.

    fmpy_client.py validate FMU
        Prints each problem fmpy.validation and read_model_description find, one per
        line; exit status 1 if there is any.
    fmpy_client.py units FMU
        Prints `NAME UNIT` for each variable as FMPy reads it (`-` for none), and the
        unit definitions as `unit NAME`.
    fmpy_client.py simulate FMU --fmi-type ModelExchange|CoSimulation --stop T
            --interval H --rtol R [--start NAME=VALUE]... [--input NAME=FILE.csv]
            --out FILE.csv
        Simulates with fmpy.simulate_fmu (CVode for Model Exchange) and writes the
        states and outputs at every output interval as CSV (`time` first). An input
        series (columns `t`, `NAME`) is handed to FMPy as `input=` (FMPy sets it at
        each communication point).
"""

import argparse
import csv
import sys

import numpy as np
from fmpy import read_model_description, simulate_fmu
from fmpy.validation import validate_fmu


def validate(path):
    problems = list(validate_fmu(path))
    try:
        read_model_description(path, validate=True)
    except Exception as e:  # the reader raises on an invalid description
        problems.append(f"read_model_description: {e}")
    for p in problems:
        print(p)
    return 1 if problems else 0


def units(path):
    md = read_model_description(path, validate=True)
    for v in md.modelVariables:
        print(v.name, v.unit or "-")
    for u in md.unitDefinitions:
        print("unit", u.name)
    return 0


def read_series(spec):
    name, _, file = spec.partition("=")
    with open(file, newline="") as f:
        rows = list(csv.DictReader(f))
    table = np.array(
        [(float(r["t"]), float(r[name])) for r in rows],
        dtype=[("time", np.float64), (name, np.float64)],
    )
    return table


def simulate(args):
    md = read_model_description(args.fmu)
    start = {}
    for s in args.start:
        name, _, value = s.partition("=")
        start[name] = float(value)
    signals = read_series(args.input) if args.input else None
    names = [v.name for v in md.modelVariables
             if v.causality == "output" or (v.causality == "local" and v.derivative is None
                                            and not v.name.startswith("der("))]
    result = simulate_fmu(
        args.fmu,
        fmi_type=args.fmi_type,
        start_time=0.0,
        stop_time=args.stop,
        output_interval=args.interval,
        relative_tolerance=args.rtol,
        start_values=start,
        input=signals,
        output=names,
    )
    with open(args.out, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["time"] + names)
        for row in result:
            w.writerow([repr(float(row["time"]))] + [repr(float(row[n])) for n in names])
    return 0


def main():
    parser = argparse.ArgumentParser()
    sub = parser.add_subparsers(dest="command", required=True)
    v = sub.add_parser("validate")
    v.add_argument("fmu")
    u = sub.add_parser("units")
    u.add_argument("fmu")
    s = sub.add_parser("simulate")
    s.add_argument("fmu")
    s.add_argument("--fmi-type", required=True, choices=["ModelExchange", "CoSimulation"])
    s.add_argument("--stop", type=float, required=True)
    s.add_argument("--interval", type=float, required=True)
    s.add_argument("--rtol", type=float, required=True)
    s.add_argument("--start", action="append", default=[])
    s.add_argument("--input")
    s.add_argument("--out", required=True)
    args = parser.parse_args()
    if args.command == "validate":
        return validate(args.fmu)
    if args.command == "units":
        return units(args.fmu)
    return simulate(args)


if __name__ == "__main__":
    sys.exit(main())
