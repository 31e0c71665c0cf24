#!/usr/bin/env bash
# Installs MuJoCo's Python bindings at one release into a virtual environment of its own,
# third_party/venv/mujoco-VERSION/ (git-ignored), for the engine adapter adapters/mujoco_adapter.py
# (engines `mujoco-py-3.17` and `mujoco-py-4.2`, adapters/registry/). Usage:
#   bash scripts/install-mujoco-python.sh 3.17.0
#   bash scripts/install-mujoco-python.sh 4.2.0
# Run again to repair a half-finished install; it does nothing when the release is in place.
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/lib/python-venv.sh

version=${1:?usage: install-mujoco-python.sh VERSION (3.17.0 or 4.2.0)}
python_venv "third_party/venv/mujoco-$version" \
    "import mujoco, sys; sys.exit(mujoco.mj_versionString() != '$version')" \
    "mujoco==$version" "numpy<3"
