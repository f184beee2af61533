#!/usr/bin/env bash
# Installs the peers kanesim is measured against into bench/.venv (a virtualenv, never
# the system Python), pinned: sympy (bench/run_sympy.sh's), PyDy with Cython and NumPy
# (its C and Cython code generation), and anfis-toolbox. Idempotent.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
venv="$(dirname "$here")/.venv"
if [[ ! -x "$venv/bin/python" ]]; then
    python3 -m venv "$venv"
fi
"$venv/bin/python" -m pip install --quiet --disable-pip-version-check \
    "sympy==${SYMPY_VERSION:-1.14.0}" pydy==0.9.4 cython==3.3.2 numpy==2.4.6 scipy==1.17.1 \
    setuptools anfis-toolbox==0.2.2
