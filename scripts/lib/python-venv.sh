# Sourced by the install scripts of Python engines (install-mujoco-python.sh, install-pybullet.sh):
#   python_venv DEST CHECK PACKAGE...
# installs PACKAGE... into a virtual environment at DEST (git-ignored, under third_party/venv/)
# unless DEST's python already passes CHECK (Python code that exits 0 when the install is right).
# Built beside DEST and moved into place at the end: a failed download or a cut-short run leaves
# no half-installed environment for an adapter to find. Run again to repair.
python_venv() {
    local dest=$1 check=$2 python=${PYTHON:-python3} scratch
    shift 2
    if [ -x "$dest/bin/python" ] && "$dest/bin/python" -c "$check" 2>/dev/null; then
        echo "$* installed in $dest"
        return 0
    fi
    command -v "$python" >/dev/null || { echo "needs $python: install Python 3.10 or newer, then run again" >&2; return 1; }
    mkdir -p "$(dirname "$dest")"
    scratch=$(mktemp -d -p "$(dirname "$dest")")
    # shellcheck disable=SC2064 # expand now: the trap must remove this scratch folder
    trap "rm -rf '$scratch'" EXIT
    "$python" -m venv "$scratch/env"
    "$scratch/env/bin/pip" install --quiet --disable-pip-version-check "$@"
    rm -rf "$dest"
    mv "$scratch/env" "$dest"
    # A moved venv's scripts name the old path; adapters run "$dest/bin/python" itself, which
    # finds its environment from its own location, so only pip's shebang is stale: rewrite it.
    sed -i "1s|.*|#!$(cd "$dest" && pwd)/bin/python|" "$dest"/bin/pip*
    "$dest/bin/python" -c "$check" || { echo "$dest: installed, but the check fails: $check" >&2; return 1; }
    echo "$* installed in $dest"
}
