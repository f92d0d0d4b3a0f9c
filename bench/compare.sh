#!/usr/bin/env bash
# Runs every benchmark program (the six reference ones, ../shared/bench/*.asl, and the eleven of
# bench/programs) on profeta, on Jason 3.2.2 (through bench/jason.sh, when Jason is built) and on
# python-agentspeak 0.2.2, each at sizes of its own, interleaved round by round, checks every
# run's done(...) line, and prints one Markdown table of their speeds and the ratios profeta /
# Jason and profeta / python-agentspeak, the worst first. The work is done by compare.py beside
# this script (Python 3 standard library only); `bench/compare.sh --help` explains every option.
set -euo pipefail

here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
if ! command -v python3 >/dev/null; then
    echo "compare: python3 is required (it runs compare.py and creates the python-agentspeak virtualenv)" >&2
    exit 2
fi
exec python3 "$here/compare.py" "$@"
