#!/usr/bin/env bash
# The Python package's tests: a virtual environment in target/python-venv, the package
# installed into it by the documented command (pip install ./python, built once by
# maturin), then pytest and the worked example. Run from anywhere; CI runs it.
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release --locked            # the CLI the tests compare against
venv=target/python-venv
[ -x "$venv/bin/python" ] || python3 -m venv "$venv"
"$venv/bin/python" -m pip install -q --upgrade pip
"$venv/bin/python" -m pip install -q "./python[test]"
"$venv/bin/python" -m pytest -q python/tests
MPLBACKEND=Agg "$venv/bin/python" examples/notebook.py --out target/python-example
