#!/usr/bin/env bash
# Installs Drake 1.51.1 (pydrake, a 42 MB manylinux_2_34 wheel; 1.51 is the last release with
# CPython 3.11 wheels, 1.52 needs 3.12) into third_party/venv/drake-1.51.1/ (git-ignored), for the
# engine adapter adapters/drake_adapter.py (engines `drake-lagged`, `drake-sap`, `drake-similar`:
# adapters/registry/drake-*.ron). Needs glibc 2.34 or newer.
# Run again to repair a half-finished install; it does nothing when it is in place.
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/lib/python-venv.sh

python_venv third_party/venv/drake-1.51.1 \
    "import importlib.metadata as m, sys, pydrake.multibody.plant; sys.exit(m.version('drake') != '1.51.1')" \
    "drake==1.51.1"
