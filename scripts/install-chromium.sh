#!/usr/bin/env bash
# Installs Debian's Chromium (package chromium, /usr/bin/chromium) for the conformance page's
# browser test (tests/page.rs, ignored by plain `cargo test`; .ci/run installs it, then runs it).
# Needs root (apt-get); does nothing when Chromium is in place.
set -euo pipefail
if command -v chromium > /dev/null; then
    exit 0
fi
if [ "$(id -u)" -ne 0 ]; then
    echo "install-chromium.sh: apt-get needs root: run it with sudo, or install Debian's package chromium" >&2
    exit 1
fi
export DEBIAN_FRONTEND=noninteractive
apt-get update -qq
apt-get install -y -qq --no-install-recommends chromium > /dev/null
chromium --version
