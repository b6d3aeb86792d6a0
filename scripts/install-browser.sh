#!/usr/bin/env bash
# Installs Debian's Chromium for the viewer's browser test
# (harness/tests/snapshots.rs, `the_viewer_renders_in_headless_chromium`),
# if it is missing. Needs root; CI runs as root.
set -euo pipefail
if [ -x /usr/bin/chromium ]; then
    exit 0
fi
echo "install-browser: installing Debian's chromium"
export DEBIAN_FRONTEND=noninteractive
apt-get update -qq
apt-get install -y -qq chromium >/dev/null
/usr/bin/chromium --version
