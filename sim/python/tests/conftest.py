"""Shared fixtures: the repository's root, the `kanesim` binary the tests compare against,
and a runner for it.

The binary is $KANESIM_BIN, else target/release/kanesim under the root. When it is
missing the comparisons are skipped, except under CI=true, where that is a failure.
"""

import json
import os
import pathlib
import subprocess

import numpy as np
import pytest

ROOT = pathlib.Path(__file__).resolve().parents[3]
MODELS = ROOT / "models"


def _binary():
    return pathlib.Path(os.environ.get("KANESIM_BIN", ROOT / "target" / "release" / "kanesim"))


@pytest.fixture(scope="session")
def cli():
    """Runs `kanesim ARGS...` from the root; returns its stdout (text). Fails on a non-zero status."""
    exe = _binary()
    if not exe.is_file():
        message = f"the kanesim binary {exe} is missing (cargo build --release -p kanesim, or set KANESIM_BIN)"
        if os.environ.get("CI") == "true":
            pytest.fail(message)
        pytest.skip(message)

    def run(*args):
        p = subprocess.run([str(exe), *map(str, args)], cwd=ROOT, capture_output=True, text=True)
        if p.returncode != 0:
            raise AssertionError(f"kanesim {' '.join(map(str, args))} failed ({p.returncode}):\n{p.stderr}")
        return p.stdout

    run.json = lambda *args: json.loads(run(*args))
    run.exe = exe
    return run


def read_csv(path):
    """A CSV file of the CLI: (header names, rows as a 2-D array)."""
    with open(path) as f:
        header = f.readline().strip().split(",")
    return header, np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)


def max_rel(a, b):
    """The largest |a - b| / max(1, |b|), elementwise over arrays of one shape."""
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    assert a.shape == b.shape, (a.shape, b.shape)
    if a.size == 0:
        return 0.0
    return float(np.max(np.abs(a - b) / np.maximum(1.0, np.abs(b))))
