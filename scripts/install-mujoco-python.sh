#!/usr/bin/env bash
# Installs MuJoCo's Python bindings at one release into a virtual environment of its own,
# third_party/venv/mujoco-VERSION/ (git-ignored), for the engine adapter adapters/mujoco_adapter.py
# (engines `mujoco-py-3.17` and `mujoco-py-4.2`, adapters/registry/). Usage:
#   bash scripts/install-mujoco-python.sh 3.17.0
#   bash scripts/install-mujoco-python.sh 4.2.0
# Run again to repair a half-finished install; it does nothing when the release is in place.
set -euo pipefail
cd "$(dirname "$0")/.."

version=${1:?usage: install-mujoco-python.sh VERSION (3.17.0 or 4.2.0)}
dest=third_party/venv/mujoco-$version
python=${PYTHON:-python3}

if [ -x "$dest/bin/python" ] && "$dest/bin/python" -c "import mujoco, sys; sys.exit(mujoco.__version__ != '$version')" 2>/dev/null; then
    echo "MuJoCo $version for Python is installed in $dest"
    exit 0
fi
command -v "$python" >/dev/null || { echo "install-mujoco-python.sh needs $python: install Python 3.10 or newer, then run again" >&2; exit 1; }

# Built beside its destination and moved into place at the end: a failed download or a
# cut-short run leaves no half-installed environment for the adapter to find. A venv records
# its own path, so it is built under the name it keeps.
mkdir -p third_party/venv
scratch=$(mktemp -d -p third_party/venv)
trap 'rm -rf "$scratch"' EXIT
"$python" -m venv "$scratch/env"
"$scratch/env/bin/pip" install --quiet --disable-pip-version-check "mujoco==$version" "numpy<3"
rm -rf "$dest"
"$python" -m venv --upgrade "$scratch/env" >/dev/null
mv "$scratch/env" "$dest"
# A moved venv's scripts name the old path; the adapter runs "$dest/bin/python" itself, which
# finds its environment from its own location, so only pip's shebang is stale: rewrite it.
sed -i "1s|.*|#!$(cd "$dest" && pwd)/bin/python|" "$dest"/bin/pip*
"$dest/bin/python" -c "import mujoco; print('MuJoCo', mujoco.mj_versionString(), 'for Python installed in $dest')"
