#!/usr/bin/env bash
# Runs the reference benchmark programs (../shared/bench/*.asl) on profeta and on
# python-agentspeak 0.2.2 and prints their speeds side by side as a Markdown table.
# The work is done by compare.py beside this script (Python 3 standard library only);
# `bench/compare.sh --help` explains every option.
set -euo pipefail

here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
if ! command -v python3 >/dev/null; then
    echo "compare: python3 is required (it runs compare.py and creates the python-agentspeak virtualenv)" >&2
    exit 2
fi
exec python3 "$here/compare.py" "$@"
