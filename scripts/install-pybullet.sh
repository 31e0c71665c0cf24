#!/usr/bin/env bash
# Installs PyBullet 3.2.7 (Bullet's Python bindings, a 103 MB wheel for CPython 3.11) and numpy,
# which its import needs, into third_party/venv/pybullet-3.2.7/ (git-ignored), for the engine
# adapter adapters/pybullet_adapter.py (engine `pybullet`, adapters/registry/pybullet.ron).
# Run again to repair a half-finished install; it does nothing when it is in place.
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/lib/python-venv.sh

python_venv third_party/venv/pybullet-3.2.7 \
    "import pybullet, sys; sys.exit(pybullet.getAPIVersion() <= 0)" \
    "pybullet==3.2.7" "numpy<3"
