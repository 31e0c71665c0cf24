#!/usr/bin/env bash
# Installs MuJoCo 3.17.0, the library mujoco-rs 7.0.0+mj-3.17.0 links, for `--features mujoco`:
# the shared library and its headers from the PyPI wheel `mujoco==3.17.0`, into
# third_party/mujoco/ (git-ignored). `.cargo/config.toml` points mujoco-rs's build script there
# and build.rs gives the binaries an rpath to it, so nothing needs exporting by hand.
# Run again to repair a half-finished install; it does nothing when the library is in place.
set -euo pipefail
cd "$(dirname "$0")/.."

version=3.17.0
# The manylinux wheel for CPython 3.11; its libmujoco.so is the same for every Python version.
wheel=mujoco-$version-cp311-cp311-manylinux_2_27_x86_64.manylinux_2_28_x86_64.whl
sha256=d66928d86a2d1b601bbaa4dc11db50214d17d5301bb8afd84721313b67ff0874
dest=third_party/mujoco

if [ -f "$dest/lib/libmujoco.so.$version" ] && [ -L "$dest/lib/libmujoco.so" ]; then
    echo "MuJoCo $version is installed in $dest"
    exit 0
fi
if [ "$(uname -sm)" != "Linux x86_64" ]; then
    echo "install-mujoco.sh fetches the Linux x86_64 wheel; on $(uname -sm), install MuJoCo $version" >&2
    echo "yourself and set MUJOCO_DYNAMIC_LINK_DIR in .cargo/config.toml to the folder holding libmujoco.so" >&2
    exit 1
fi
for tool in pip unzip sha256sum; do
    command -v "$tool" >/dev/null || { echo "install-mujoco.sh needs $tool: install it, then run again" >&2; exit 1; }
done

# Everything is built in a scratch folder and moved into place at the end: a failed download
# or a cut-short run leaves no half-installed library for cargo to find.
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT
pip download --quiet --no-deps --only-binary=:all: --platform manylinux_2_28_x86_64 \
    --python-version 3.11 "mujoco==$version" -d "$scratch"
if ! echo "$sha256  $scratch/$wheel" | sha256sum --check --quiet; then
    echo "the downloaded $wheel does not have the sha256 this script expects ($sha256)" >&2
    exit 1
fi
unzip -q "$scratch/$wheel" "mujoco/libmujoco.so.$version" 'mujoco/include/*' -d "$scratch/wheel"
mkdir -p "$scratch/mujoco/lib"
mv "$scratch/wheel/mujoco/libmujoco.so.$version" "$scratch/mujoco/lib/"
mv "$scratch/wheel/mujoco/include" "$scratch/mujoco/include"
# The build links `libmujoco.so`; the binaries load the versioned name recorded in the library.
ln -s "libmujoco.so.$version" "$scratch/mujoco/lib/libmujoco.so"
mkdir -p third_party
rm -rf "$dest"
mv "$scratch/mujoco" "$dest"
echo "MuJoCo $version installed in $dest; build with: cargo build --features mujoco"
