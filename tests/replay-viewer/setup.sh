#!/usr/bin/env bash
# Installs what the replay viewer's browser test (tests/tests/viewer.rs) needs: Debian's
# `chromium` package, which provides /usr/bin/chromium. Does nothing when it is already there,
# so CI can call it on every run:
#
#     tests/replay-viewer/setup.sh && cargo test -p profeta-replay
#
# The test fails, naming this script, when Chromium is missing. Installing needs root or sudo.
# Elsewhere than Debian, install Chromium by other means and set PROFETA_CHROMIUM to its path
# (this script then only checks that it exists).
set -euo pipefail

if [ -n "${PROFETA_CHROMIUM:-}" ]; then
    if [ -x "$PROFETA_CHROMIUM" ]; then
        echo "replay-viewer: using $PROFETA_CHROMIUM"
        exit 0
    fi
    echo "replay-viewer: PROFETA_CHROMIUM=$PROFETA_CHROMIUM is not an executable" >&2
    exit 1
fi

if [ -x /usr/bin/chromium ]; then
    echo "replay-viewer: $(/usr/bin/chromium --version 2>/dev/null || echo /usr/bin/chromium) is installed"
    exit 0
fi

if ! command -v apt-get >/dev/null; then
    echo "replay-viewer: /usr/bin/chromium is missing and there is no apt-get: install" \
        "Chromium and set PROFETA_CHROMIUM to its path" >&2
    exit 1
fi

sudo=()
if [ "$(id -u)" -ne 0 ]; then
    if ! command -v sudo >/dev/null; then
        echo "replay-viewer: installing chromium needs root or sudo" >&2
        exit 1
    fi
    sudo=(sudo)
fi

echo "replay-viewer: installing Debian's chromium package" >&2
export DEBIAN_FRONTEND=noninteractive
"${sudo[@]}" apt-get update -q
"${sudo[@]}" apt-get install -y -q chromium
/usr/bin/chromium --version
