#!/usr/bin/env python3
"""profeta, Jason 3.2.2 and python-agentspeak 0.2.2, side by side.

Runs every benchmark program (the six reference ones, count churn query plans plans_same
concurrent, copies of ../shared/bench, and the eleven of bench/programs: findall_rules fib
failure rules_list belief_chain alternatives intentions200 grid loops testgoals strings) on
three engines:

  profeta            `profeta run FILE.asl` (a release build),
  Jason 3.2.2        `bench/jason.sh run FILE.asl` (the build bench/jason.sh makes),
  python-agentspeak  ../shared/bench/pyrun.py in a virtualenv holding agentspeak 0.2.2,

checks that every run printed the `done(...)` line a correct run prints at its size, and prints
one Markdown table of the work each engine did per second of its measured loop (the
`elapsed_ns(N)` the program prints itself), with the ratios profeta / Jason and profeta /
python-agentspeak, the worst profeta / Jason ratio first.

Each engine runs each program at its own size (the bound of the program's measured loop,
rewritten exactly as bench/src/lib.rs does), chosen in SIZES below. The runs are interleaved:
round 1 runs every program on every engine, then round 2, and so on, so that the machine's
drift (other work, thermal state) falls on all engines alike.

Standard library only: the virtualenv it creates holds python-agentspeak alone.
"""

import argparse
import datetime
import json
import os
import platform
import re
import shutil
import signal
import statistics
import subprocess
import sys
import tempfile
import time
import venv
from pathlib import Path

AGENTSPEAK_VERSION = "0.2.2"

ROOT = Path(__file__).resolve().parent.parent
OWN_PROGRAMS = ROOT / "bench" / "programs"
JASON_SH = ROOT / "bench" / "jason.sh"

ENGINES = ("profeta", "jason", "python")
ENGINE_LABEL = {"profeta": "profeta", "jason": "Jason", "python": "python-agentspeak"}

# A run's measured loop should last at least this long on each engine at the full sizes (a note
# says when it does not, so that SIZES can be raised): Jason's JIT needs several seconds to warm.
MIN_SECONDS = {"profeta": 1.0, "jason": 5.0, "python": 1.0}
MAX_SECONDS = {"profeta": 10.0, "jason": 30.0, "python": 10.0}

# profeta's limits, raised so that no size below hits them: the programs end with .stopMAS (the
# timeout guards against one that does not), and belief_chain keeps its whole chain on one
# intention's stack (Jason does too; Jason has no limit on it). See programs/expected.md.
PROFETA_LIMITS = [
    "--wall-clock",
    "--max-cycles", "1000000000000000",
    "--limit", "stack-depth=100000000",
    "--limit", "plans=10000000",
]


class Program:
    """One benchmark program: its loop knob, units of work per knob step and unit
    (bench/src/lib.rs, `ALL`), and whether it is a copy of ../shared/bench."""

    def __init__(self, name, knob, per_step, unit, reference):
        self.name = name
        self.knob = knob
        self.per_step = per_step
        self.unit = unit
        self.reference = reference

    def source(self, text, size):
        """`text` with the bound after the first occurrence of the knob set to `size`, nothing
        else changed (bench/src/lib.rs, `Bench::source`)."""
        at = text.find(self.knob)
        if at < 0:
            raise ValueError("%s: no `%s` (the loop bound) in the program" % (self.name, self.knob))
        start = at + len(self.knob)
        end = start
        while end < len(text) and text[end].isascii() and text[end].isdigit():
            end += 1
        return text[:start] + str(size) + text[end:]

    def work(self, size):
        """Units of work a run at `size` does (bench/src/lib.rs, `Bench::work`)."""
        return size * self.per_step

    def expected_done(self, size):
        """The `done(...)` line a correct run at `size` prints, without spaces, as Jason writes
        terms.

        KEEP IN SYNC with bench/src/lib.rs, `Bench::expected_done` (whose test checks the
        formulas against the lines Jason 3.2.2 printed, bench/programs/expected.md)."""
        n = size
        name = self.name
        if name == "query":
            return "done(query,%d,%d)" % (n, sum(3 * (c % 10000) for c in range(n)))
        if name == "concurrent":
            return "done(concurrent,[%s])" % ",".join([str(n)] * 10)
        if name == "findall_rules":
            return "done(findall_rules,%d,%d)" % (n, n * 23400)
        if name == "fib":
            return "done(fib,%d,%d)" % (n, n * 610)
        if name == "failure":
            return "done(failure,%d,%d,%d,%d)" % (n, n, (n + 2) // 3, (n + 1) // 3)
        if name == "rules_list":
            return "done(rules_list,%d,%d)" % (n, n * 178)
        if name == "belief_chain":
            return "done(belief_chain,%d,1,0)" % n
        if name == "alternatives":
            # sum of i % 8 for i < n: 28 per full block of 8, then 0 + 1 + ... + (n % 8 - 1)
            r = n % 8
            return "done(alternatives,%d,%d)" % (n, (n // 8) * 28 + r * (r - 1) // 2)
        if name == "intentions200":
            return "done(intentions200,200,%d,%d)" % (n, n)
        if name == "grid":
            return "done(grid,%d,%d,114,270)" % (n, n * 114)
        if name == "loops":
            return "done(loops,%d,%d)" % (n, n * 22101)
        if name == "testgoals":
            # sum of 9 + r % 7 for r < n
            r = n % 7
            return "done(testgoals,%d,%d)" % (n, 9 * n + (n // 7) * 21 + r * (r - 1) // 2)
        if name == "strings":
            return 'done(strings,%d,%d,"%s")' % (n, n * 45, "abc" * 15)
        return "done(%s,%d)" % (name, n)


# The programs, in the order of bench/src/lib.rs `ALL` (knob, units per step, unit: keep in sync).
PROGRAMS = [
    Program("count", "I < ", 1, "plan executions", True),
    Program("churn", "C < ", 1, "iterations", True),
    Program("query", "C < ", 1, "iterations", True),
    Program("plans", "R < ", 1000, "plan executions", True),
    Program("plans_same", "R < ", 1000, "plan executions", True),
    Program("concurrent", "K < ", 10, "plan executions", True),
    Program("findall_rules", "R < ", 1, "rounds", False),
    Program("fib", "R < ", 1973, "plan executions", False),
    Program("failure", "R < ", 1, "rounds", False),
    Program("rules_list", "R < ", 1, "rounds", False),
    Program("belief_chain", "N < ", 1, "links", False),
    Program("alternatives", "I < ", 1, "calls", False),
    Program("intentions200", "K < ", 200, "plan executions", False),
    Program("grid", "R < ", 1, "rounds", False),
    Program("loops", "R < ", 1, "rounds", False),
    Program("testgoals", "R < ", 1, "rounds", False),
    Program("strings", "R < ", 1, "rounds", False),
]
BY_NAME = {p.name: p for p in PROGRAMS}

# Sizes (the loop bound, not the work: work = size x units per step), per program and engine,
# for a full run and for --quick.
#
# Full sizes aim at a measured loop of about 2-3 s on profeta and python-agentspeak (inside 1-10 s
# with room for the engine to get 3x faster or slower), and at 6 s or more on Jason (JIT warm).
# The Jason sizes are those of jason-figures-2026-12-22.md (where Jason's loop ran 6.2 s or more
# on a loaded 2-core machine), except count (8,000,000 -> 10,000,000), churn (1,200,000 ->
# 1,600,000), failure (200,000 -> 400,000), testgoals (800,000 -> 1,000,000) and strings
# (50,000 -> 70,000), whose loops lasted 4.5 to 5.9 s at the old sizes in later runs on the same
# machine (2026-12-22, compare.sh --repeat 3: failure 4.5 s, strings 5.0 s, testgoals 5.6 s;
# failure still 5.5 s at 300,000). Rates
# they were chosen from (2026-12-22, 2 cores, AMD EPYC), in units of work per second:
#   profeta (commit 1f68508): count 3.9 M, churn 2.2 M, query 0.9 M, plans 6.3 M, plans_same
#     4.5 M, concurrent 4.3 M, findall_rules 5.4 k, fib 3.1 M, failure 344 k, rules_list 11 k,
#     belief_chain 870 k, alternatives 770 k, intentions200 4.1 M, grid 356, loops 10 k,
#     testgoals 790 k, strings 52 k;
#   python-agentspeak: count 43 k, churn 21 k, query 41, plans 71 k, plans_same 900,
#     concurrent 44 k, findall_rules 54, fib 36 k, rules_list 66, belief_chain 10 k,
#     alternatives 7.2 k, intentions200 35 k, testgoals 7.2 k, strings 790.
# failure, grid and loops run on python-agentspeak at a small size, once: it cannot run them
# right (PYTHON_CANNOT below), and the run only confirms that.
# Raise a size when the run prints a note that a loop was shorter than MIN_SECONDS.
#                 program:         (profeta,     Jason,      python)
SIZES = {
    False: {
        "count":         (10_000_000, 10_000_000, 120_000),
        "churn":         (5_000_000,  1_600_000,  60_000),
        "query":         (2_000_000,  10_000,     150),
        "plans":         (15_000,     4_000,      300),
        "plans_same":    (10_000,     100,        3),
        "concurrent":    (1_000_000,  700_000,    15_000),
        "findall_rules": (12_000,     3_000,      150),
        "fib":           (4_000,      1_600,      40),
        "failure":       (800_000,    400_000,    30),
        "rules_list":    (25_000,     10_000,     150),
        "belief_chain":  (2_000_000,  18_000,     20_000),
        "alternatives":  (2_000_000,  800_000,    20_000),
        "intentions200": (50_000,     35_000,     500),
        "grid":          (800,        80,         2),
        "loops":         (25_000,     6_000,      3),
        "testgoals":     (2_000_000,  1_000_000,  18_000),
        "strings":       (120_000,    70_000,     2_000),
    },
    # --quick: a fraction of a second per run (Jason's is mostly its 0.5-1 s start-up); the
    # whole script then takes about a minute. It checks that everything works; its figures
    # say little (Jason's JIT is cold).
    True: {
        "count":         (20_000,     1_000,      2_000),
        "churn":         (20_000,     1_000,      2_000),
        "query":         (12_000,     100,        10),
        "plans":         (20,         3,          5),
        "plans_same":    (20,         2,          1),
        "concurrent":    (2_000,      100,        200),
        "findall_rules": (30,         3,          3),
        "fib":           (20,         2,          2),
        "failure":       (3_000,      30,         30),
        "rules_list":    (100,        10,         10),
        "belief_chain":  (3_000,      100,        100),
        "alternatives":  (3_000,      100,        1_000),
        "intentions200": (200,        5,          5),
        "grid":          (4,          2,          2),
        "loops":         (100,        3,          3),
        "testgoals":     (3_000,      100,        1_000),
        "strings":       (500,        20,         20),
    },
}

# What python-agentspeak 0.2.2 cannot do (bench/programs/expected.md): the cell shows the label
# instead of a rate, and a failed or wrong run of these is not an error of the comparison.
PYTHON_CANNOT = {
    "failure": ("cannot run", "no -!g failure handling (`recovery plans are ignored`): "
                              "the first .fail ends the run"),
    "grid": ("cannot run", "a conjunction as the query of .findall "
                           "(`error: literal in boolean context`)"),
    "loops": ("wrong answer", "later rounds build longer lists; the total changes from run to "
                              "run (and some runs stop on an IndexError in .nth)"),
}


def say(message):
    print("compare: " + message, file=sys.stderr, flush=True)


def fail_setup(message):
    say(message)
    sys.exit(2)


def parse_args(argv):
    parser = argparse.ArgumentParser(
        prog="bench/compare.sh",
        formatter_class=argparse.RawDescriptionHelpFormatter,
        description="""\
Runs the benchmark programs on profeta, on Jason 3.2.2 and on python-agentspeak %s, and prints
one Markdown table: program, unit of work, each engine's operations per second (work / the
median elapsed_ns of the measured loop, as the program prints it; the median loop time in
parentheses), and the ratios profeta / Jason and profeta / python-agentspeak. The rows are
sorted with the worst profeta / Jason ratio first; a line above the table gives the worst
ratio against each peer, and the lines above it the date, the machine, the commit and the
engines' versions.

The programs: the six reference ones (count churn query plans plans_same concurrent, read from
--programs) and the eleven of bench/programs (findall_rules fib failure rules_list
belief_chain alternatives intentions200 grid loops testgoals strings).

What it does, in order:
  1. finds pyrun.py and the six reference programs in --programs (default ../shared/bench
     beside the repository) and warns if bench/programs/*.asl are no longer copies of them;
  2. creates a virtualenv in ${XDG_CACHE_HOME:-~/.cache}/profeta/bench-venv (or --venv) and
     installs agentspeak==%s from PyPI into it, unless it is there already;
  3. builds profeta (cargo build --release -p profeta-host --bin profeta, in the target dir
     cargo reports, so CARGO_TARGET_DIR is respected; with --build-head, of the committed
     tree unpacked by git archive into a temporary folder), unless the environment variable
     PROFETA names an already-built profeta binary; the binary is copied aside, so that a
     build made during the comparison cannot change what is measured;
  4. looks for Jason's build (bench/jason.sh where). Without one the Jason column is left
     out, with a note saying how to build it (bench/jason.sh build SRC); that alone does not
     change the exit code;
  5. sets each program's loop bound (the number after its knob, e.g. `I < ` in count.asl) to
     a size chosen per engine (SIZES in compare.py: about 2-3 s a run on profeta and
     python-agentspeak, 6 s or more on Jason so that its JIT is warm), and runs --repeat
     rounds; each round runs every program on every engine, so that the machine's drift
     falls on all engines alike. Every run's done(...) line is checked against what a correct
     run prints at that size (the formulas of bench/src/lib.rs).
     python-agentspeak cannot run failure and grid, and gives wrong answers on loops
     (bench/programs/expected.md): it runs them once at a small size, and the table says
     "cannot run" / "wrong answer" there, which is not an error.

A failed run (non-zero exit, timeout, no elapsed_ns or done line) or a wrong done(...) is
reported on stderr with the program, the engine, the expected and the printed line and the tail
of its output; that engine is not run again on that program, its cell says FAILED or WRONG
ANSWER, the other cells are still measured, and the exit code is then 1. Progress goes to
stderr, the table to stdout. Exit code 2: a setup problem (no pyrun.py, no virtualenv, no
profeta); 130: interrupted (the table has the rounds finished so far).
"""
        % (AGENTSPEAK_VERSION, AGENTSPEAK_VERSION),
        epilog="""\
environment:
  PROFETA            an already-built profeta binary to measure (no cargo build)
  CARGO_TARGET_DIR   where cargo builds profeta when PROFETA is not set
  XDG_CACHE_HOME     the cache folder that holds profeta/bench-venv (default ~/.cache)
  PROFETA_JASON_DIR  Jason's build directory (bench/jason.sh --help)
  JASON_JAVA_OPTS    more JVM options for Jason's runs (bench/jason.sh --help)

examples:
  bench/compare.sh --quick
  bench/compare.sh --repeat 3 --markdown /tmp/compare.md
  PROFETA=target/release/profeta bench/compare.sh query plans_same
  bench/compare.sh --engines profeta,jason --repeat 1""",
    )
    parser.add_argument(
        "programs_wanted",
        nargs="*",
        metavar="PROGRAM",
        help="run only these programs (default: all %d)" % len(PROGRAMS),
    )
    parser.add_argument(
        "--programs",
        metavar="DIR",
        type=Path,
        default=ROOT.parent / "shared" / "bench",
        help="the folder with pyrun.py and the six reference programs (count churn query plans "
        "plans_same concurrent; default: ../shared/bench relative to the repository root); the "
        "other programs are read from bench/programs",
    )
    parser.add_argument(
        "--repeat",
        metavar="N",
        type=int,
        default=3,
        help="rounds: runs per program and engine; the table shows the median (default: 3)",
    )
    parser.add_argument(
        "--quick",
        action="store_true",
        help="small sizes on every engine and one round (unless --repeat is given): checks "
        "that everything works in about a minute, measures little",
    )
    parser.add_argument(
        "--engines",
        metavar="LIST",
        default=",".join(ENGINES),
        help="the engines to run, comma-separated, among profeta, jason, python (default: "
        "all three; profeta is always run)",
    )
    parser.add_argument(
        "--build-head",
        action="store_true",
        help="build profeta from the committed tree (git archive HEAD, unpacked in a temporary "
        "folder) rather than the working tree, e.g. while the working tree is mid-edit (in the "
        "same target dir: its release/profeta is then HEAD's build until the next cargo build)",
    )
    parser.add_argument(
        "--markdown",
        metavar="FILE",
        type=Path,
        help="also write the lines above the table, the table and the notes to FILE",
    )
    parser.add_argument(
        "--timeout",
        metavar="SECONDS",
        type=float,
        default=300.0,
        help="a run that takes longer is killed and reported as failed (default: 300)",
    )
    parser.add_argument(
        "--venv",
        metavar="DIR",
        type=Path,
        help="the virtualenv for python-agentspeak (default: "
        "${XDG_CACHE_HOME:-~/.cache}/profeta/bench-venv)",
    )
    repeat_given = any(a == "--repeat" or a.startswith("--repeat=") for a in argv)
    args = parser.parse_args(argv)
    unknown = [n for n in args.programs_wanted if n not in BY_NAME]
    if unknown:
        parser.error(
            "unknown program %s: the programs are %s"
            % (", ".join(unknown), ", ".join(p.name for p in PROGRAMS))
        )
    engines = [e.strip() for e in args.engines.split(",") if e.strip()]
    bad = [e for e in engines if e not in ENGINES]
    if bad:
        parser.error("unknown engine %s: the engines are %s" % (", ".join(bad), ", ".join(ENGINES)))
    args.engines = [e for e in ENGINES if e in engines or e == "profeta"]
    if args.quick and not repeat_given:
        args.repeat = 1
    if args.repeat < 1:
        parser.error("--repeat must be at least 1")
    if args.timeout <= 0:
        parser.error("--timeout must be positive")
    return args


# ---------------------------------------------------------------------------------------------
# setup


def check_programs(programs_dir):
    """Stops unless `programs_dir` has pyrun.py; warns where bench/programs differs from it."""
    if not (programs_dir / "pyrun.py").is_file():
        fail_setup(
            "python-agentspeak runs need ../shared/bench/pyrun.py (and the six reference "
            "programs beside it), and %s has no pyrun.py; pass --programs DIR to name the "
            "folder that does, or --engines profeta,jason to leave python-agentspeak out"
            % programs_dir
        )
    check_copies(programs_dir)


def check_copies(programs_dir):
    if not OWN_PROGRAMS.is_dir():
        say("warning: %s does not exist, so its copies of the programs cannot be checked"
            % OWN_PROGRAMS)
        return
    theirs = {p.name for p in programs_dir.glob("*.asl")}
    # bench/programs also holds programs of its own (programs/expected.md), which have no
    # original: only the reference programs' copies are checked.
    reference = {program.name + ".asl" for program in PROGRAMS if program.reference}
    ours = {p.name for p in OWN_PROGRAMS.glob("*.asl")} & (reference | theirs)
    for name in sorted(theirs | ours):
        if name not in ours:
            say("warning: %s is not copied in %s" % (programs_dir / name, OWN_PROGRAMS))
        elif name not in theirs:
            say("warning: %s has no original in %s" % (OWN_PROGRAMS / name, programs_dir))
        elif (OWN_PROGRAMS / name).read_bytes() != (programs_dir / name).read_bytes():
            say(
                "warning: %s differs from %s (this comparison runs the latter)"
                % (OWN_PROGRAMS / name, programs_dir / name)
            )


def program_path(args, program):
    """Where a program is read from: the six reference programs from --programs (the shared
    originals; bench/programs' copies when --programs has none), the others from
    bench/programs."""
    if program.reference:
        shared = args.programs / (program.name + ".asl")
        if shared.is_file():
            return shared
    return OWN_PROGRAMS / (program.name + ".asl")


def default_venv():
    # The virtualenv lives in the user's cache, not in the repository: one install serves every
    # clone and worktree (and CI, whose cargo target dir is in the same cache folder), `git clean`
    # does not throw it away, and nothing in it can be committed by mistake.
    cache = os.environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
    return Path(cache) / "profeta" / "bench-venv"


def venv_python(path):
    return path / ("Scripts/python.exe" if os.name == "nt" else "bin/python")


def installed_agentspeak(python):
    probe = "import importlib.metadata as m; print(m.version('agentspeak'))"
    result = subprocess.run([str(python), "-c", probe], capture_output=True, text=True)
    return result.stdout.strip() if result.returncode == 0 else None


def ensure_venv(path):
    """The virtualenv's python, with agentspeak==AGENTSPEAK_VERSION installed."""
    python = venv_python(path)
    if not python.exists():
        say("creating the virtualenv %s" % path)
        try:
            venv.EnvBuilder(with_pip=True, clear=path.exists()).create(str(path))
        except Exception as error:  # ensurepip missing (Debian: python3-venv), no space...
            fail_setup("could not create the virtualenv %s: %s" % (path, error))
    version = installed_agentspeak(python)
    if version != AGENTSPEAK_VERSION:
        say(
            "installing agentspeak==%s from PyPI into %s%s"
            % (AGENTSPEAK_VERSION, path, "" if version is None else " (it has %s)" % version)
        )
        command = [str(python), "-m", "pip", "install", "--quiet", "--disable-pip-version-check",
                   "agentspeak==" + AGENTSPEAK_VERSION]
        if subprocess.run(command, stdout=sys.stderr).returncode != 0:
            fail_setup("could not install agentspeak==%s into %s" % (AGENTSPEAK_VERSION, path))
        version = installed_agentspeak(python)
        if version != AGENTSPEAK_VERSION:
            fail_setup("%s still does not import agentspeak %s" % (path, AGENTSPEAK_VERSION))
    return python


def ensure_profeta(commit, keep_in):
    """The profeta binary to measure, copied into `keep_in` (so that a build made while the
    comparison runs cannot swap it), and how it came: $PROFETA if set, else a fresh release
    build of the working tree, or, given a `commit`, of that commit (git archive COMMIT,
    unpacked in a temporary folder: the working tree may be mid-edit)."""
    given = os.environ.get("PROFETA")
    if given:
        binary = Path(given)
        if not (binary.is_file() and os.access(binary, os.X_OK)):
            fail_setup("PROFETA=%s is not an executable file" % given)
        return keep_copy(binary.resolve(), keep_in), "PROFETA"
    tree = ROOT
    if commit:
        tree = keep_in / ("tree-" + commit)
        tree.mkdir()
        say("unpacking the committed tree (git archive %s) into %s" % (commit, tree))
        archive = subprocess.Popen(["git", "archive", "--format=tar", commit], cwd=ROOT,
                                   stdout=subprocess.PIPE)
        unpacked = subprocess.run(["tar", "-x", "-C", str(tree)], stdin=archive.stdout)
        archive.stdout.close()
        if archive.wait() != 0 or unpacked.returncode != 0:
            fail_setup("git archive %s | tar -x failed" % commit)
    try:
        say("building profeta in %s: cargo build --release -p profeta-host --bin profeta" % tree)
        build = ["cargo", "build", "--release", "-p", "profeta-host", "--bin", "profeta"]
        if subprocess.run(build, cwd=tree, stdout=sys.stderr).returncode != 0:
            fail_setup(
                "the build of profeta failed (%s; set PROFETA to measure a binary built before)"
                % ("commit %s" % commit if commit else
                   "the working tree: --build-head builds the committed tree instead"))
        metadata = subprocess.run(
            ["cargo", "metadata", "--format-version", "1", "--no-deps"],
            cwd=tree, capture_output=True, text=True, check=True,
        )
    except FileNotFoundError:
        fail_setup("cargo is not on PATH: install rustup (https://rustup.rs) or set PROFETA")
    except subprocess.CalledProcessError as error:
        fail_setup("cargo metadata failed: %s" % error.stderr.strip())
    target = Path(json.loads(metadata.stdout)["target_directory"])
    binary = target / "release" / ("profeta.exe" if os.name == "nt" else "profeta")
    if not binary.is_file():
        fail_setup("cargo built profeta but %s is not there" % binary)
    return keep_copy(binary, keep_in), "build-head" if commit else "cargo build"


def keep_copy(binary, folder):
    copy = folder / binary.name
    shutil.copy2(binary, copy)
    return copy


def find_jason():
    """Jason's build info (`bench/jason.sh where`: key=value lines) as a dict, or (None, why)."""
    try:
        result = subprocess.run(["bash", str(JASON_SH), "where"], capture_output=True, text=True)
    except OSError as error:
        return None, "cannot run %s: %s" % (JASON_SH, error)
    if result.returncode != 0:
        return None, (result.stderr.strip() or result.stdout.strip() or "bench/jason.sh where failed")
    lines = result.stdout.strip().splitlines()
    info = {"jar": lines[0] if lines else "?"}
    for line in lines[1:]:
        if "=" in line:
            key, value = line.split("=", 1)
            info[key] = value
    java = first_line_of(["java", "-version"], stderr=True)
    if java is None:
        return None, "Jason is built (%s) but `java -version` fails: is a JDK >= 17 on PATH?" % info["jar"]
    info["java"] = java
    return info, None


# ---------------------------------------------------------------------------------------------
# runs


class RunError(Exception):
    """What went wrong with a run (one line), and the tail of what it printed."""

    def __init__(self, message, details=""):
        super().__init__(message)
        self.message = message
        self.details = details


def tail(text, lines=12):
    kept = text.strip().splitlines()[-lines:]
    return "\n".join("    | " + l[:300] for l in kept) if kept else "    | (nothing)"


def parse_output(stdout):
    """(elapsed_ns, first done line without whitespace, number of done lines). python-agentspeak
    puts the agent's name before what it prints (`count done(count, 100000)`)."""
    elapsed, done, dones = None, None, 0
    for line in stdout.splitlines():
        if elapsed is None:
            m = re.search(r"elapsed_ns\((\d+)\)", line)
            if m:
                elapsed = int(m.group(1))
        at = line.find("done(")
        if at >= 0:
            dones += 1
            if done is None:
                done = re.sub(r"\s+", "", line[at:])
    return elapsed, done, dones


def run_once(command, cwd, timeout):
    """Runs one engine on one file: (elapsed_ns, done, number of done lines, stdout+stderr), or
    RunError. The command runs in a session of its own, so that a timeout kills it with every
    child (bench/jason.sh's JVM)."""
    started = time.monotonic()
    try:
        child = subprocess.Popen(command, cwd=cwd, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                                 stdin=subprocess.DEVNULL, text=True, start_new_session=True)
    except OSError as error:
        raise RunError("could not start %s: %s" % (command[0], error))
    try:
        stdout, stderr = child.communicate(timeout=timeout)
    except subprocess.TimeoutExpired:
        kill_group(child)
        stdout, stderr = child.communicate()
        raise RunError("timed out after %g s" % timeout,
                       "; the tail of its stderr:\n" + tail(stderr or ""))
    except BaseException:  # ^C: do not leave a JVM behind
        kill_group(child)
        raise
    wall = time.monotonic() - started
    where = stderr if stderr.strip() else stdout
    which = "stderr" if stderr.strip() else "stdout (stderr was empty)"
    if child.returncode != 0:
        raise RunError(
            "exited with code %d after %.1f s" % (child.returncode, wall),
            "; the tail of its %s:\n%s" % (which, tail(where)),
        )
    elapsed, done, dones = parse_output(stdout)
    missing = [what for what, v in (("elapsed_ns(...)", elapsed), ("done(...)", done)) if v is None]
    if missing:
        raise RunError(
            "printed no %s line (exit code 0, %.1f s)" % (" and no ".join(missing), wall),
            "; the tail of its %s:\n%s" % (which, tail(where)),
        )
    return elapsed, done, dones


def kill_group(child):
    """Kills a run started with start_new_session and everything in its session: killing its
    process group is not enough, since coreutils' `timeout` (which bench/jason.sh runs the JVM
    under) moves itself and the JVM to a process group of their own."""
    victims = {child.pid}
    for stat in Path("/proc").glob("[0-9]*/stat"):
        try:
            # pid (comm) state ppid pgrp session ...: comm may hold spaces, so split after ')'
            fields = stat.read_text().rsplit(")", 1)[1].split()
            if int(fields[3]) == child.pid:
                victims.add(int(stat.parent.name))
        except (OSError, IndexError, ValueError):
            pass
    for pid in victims:
        try:
            os.kill(pid, signal.SIGKILL)
        except (ProcessLookupError, PermissionError):
            pass


class Cell:
    """One engine's runs of one program at one size."""

    def __init__(self, program, engine, size):
        self.program = program
        self.engine = engine
        self.size = size
        self.elapsed = []
        self.status = None  # None while fine; else the label the table shows instead of a rate
        self.known = None  # python-agentspeak: (label, why) from PYTHON_CANNOT
        self.path = None
        self.done_lines = 0

    def median_ns(self):
        return statistics.median(self.elapsed) if self.elapsed and self.status is None else None

    def rate(self):
        median = self.median_ns()
        return self.program.work(self.size) / (median / 1e9) if median else None


class Comparison:
    def __init__(self, args, profeta, python, workdir):
        self.args = args
        self.profeta = profeta
        self.python = python
        self.workdir = workdir
        self.errors = []
        self.notes = []

    def error(self, message, details=""):
        """Reports one error now, and keeps its first line for the summary at the end."""
        self.errors.append(message)
        say("ERROR: " + message + details)

    def note(self, message):
        if message not in self.notes:
            self.notes.append(message)
            say("note: " + message)

    def command(self, engine, path):
        if engine == "profeta":
            return [str(self.profeta), "run", str(path)] + PROFETA_LIMITS
        if engine == "jason":
            # jason.sh's own timeout stops the JVM a little before ours would kill everything.
            return ["bash", str(JASON_SH), "run", "--timeout", "%g" % max(1.0, self.args.timeout - 10),
                    str(path)]
        return [str(self.python), str(self.args.programs / "pyrun.py"), str(path)]

    def cell(self, program, engine):
        """A cell with its program file written at the engine's size (or a failed cell)."""
        sizes = SIZES[self.args.quick][program.name]
        size = sizes[ENGINES.index(engine)]
        cell = Cell(program, engine, size)
        if engine == "python" and program.name in PYTHON_CANNOT:
            cell.known = PYTHON_CANNOT[program.name]
        source_file = program_path(self.args, program)
        try:
            source = program.source(source_file.read_text(), size)
        except (OSError, ValueError) as error:
            cell.status = "FAILED"
            self.error("%s, %s: %s" % (program.name, ENGINE_LABEL[engine], error))
            return cell
        # The file keeps the program's name: python-agentspeak and Jason name the agent after it.
        folder = self.workdir / ("%s-%s-%d" % (engine, program.name, size))
        folder.mkdir(exist_ok=True)
        cell.path = folder / (program.name + ".asl")
        cell.path.write_text(source)
        return cell

    def run(self, cell, round_number):
        """One run of a cell (round `round_number`, from 1); records its time or its failure."""
        program, engine, size = cell.program, cell.engine, cell.size
        label = ENGINE_LABEL[engine]
        if cell.status is not None:
            return
        if cell.known and round_number > 1:
            return  # python-agentspeak on a program it cannot run: once is enough
        say(
            "round %d/%d: %s on %s, size %s (%s %s)"
            % (round_number, self.args.repeat, program.name, label, "{:,}".format(size),
               "{:,}".format(program.work(size)), program.unit)
        )
        expected = program.expected_done(size)
        try:
            elapsed, done, dones = run_once(self.command(engine, cell.path), cell.path.parent,
                                            self.args.timeout)
        except RunError as error:
            if cell.known:
                cell.status = cell.known[0]
                self.note("python-agentspeak on %s: %s, as expected (%s): %s"
                          % (program.name, cell.known[0], cell.known[1], error.message))
                say("  %s%s" % (error.message, error.details))
                return
            cell.status = "FAILED"
            self.error("%s on %s at size %d: %s" % (program.name, label, size, error.message),
                       error.details)
            return
        if done != expected:
            if cell.known:
                cell.status = cell.known[0]
                self.note("python-agentspeak on %s at size %d: %s, as expected (%s): printed %s, "
                          "a correct run prints %s"
                          % (program.name, size, cell.known[0], cell.known[1], done, expected))
                return
            cell.status = "WRONG ANSWER"
            self.error(
                "%s on %s at size %d printed a WRONG done line: expected %s, got %s"
                % (program.name, label, size, expected, done)
            )
            return
        if cell.known:
            self.note("python-agentspeak printed the right line on %s at size %d, which "
                      "bench/programs/expected.md says it cannot (%s): update PYTHON_CANNOT and "
                      "SIZES in bench/compare.py" % (program.name, size, cell.known[1]))
            cell.status = cell.known[0] + " (but this run was right)"
            return
        if dones > 1:
            self.note("%s on %s printed %d done(...) lines (the first is checked)"
                      % (program.name, label, dones))
        cell.elapsed.append(elapsed)
        seconds = elapsed / 1e9
        say("  elapsed %.3f s, %s %s/s" % (seconds, sig3(program.work(size) / seconds), program.unit))


def measure(comparison, programs, engines):
    """Runs the rounds; returns {program name: {engine: Cell}} and whether ^C stopped it."""
    cells = {p.name: {e: comparison.cell(p, e) for e in engines} for p in programs}
    rounds = comparison.args.repeat
    try:
        for r in range(1, rounds + 1):
            for i, program in enumerate(programs):
                # The engines take turns in a rotating order, so that none always runs right
                # after another's (a JVM's exit, a cache full of another's data).
                k = (r - 1 + i) % len(engines)
                for engine in engines[k:] + engines[:k]:
                    comparison.run(cells[program.name][engine], r)
    except KeyboardInterrupt:
        say("interrupted: the table has the runs finished so far")
        return cells, True
    return cells, False


# ---------------------------------------------------------------------------------------------
# the table


def sig3(x):
    """`x` to three significant figures, with k / M for thousands and millions."""
    if x == 0:
        return "0"
    for scale, suffix in ((1e9, " G"), (1e6, " M"), (1e3, " k")):
        if abs(x) >= scale:
            return sig3_plain(x / scale) + suffix
    return sig3_plain(x)


def sig3_plain(x):
    rounded = float("%.3g" % x)
    if abs(rounded) >= 100:
        return str(int(round(rounded)))
    return "%#.3g" % rounded  # 10.0, not 10


def ratio_text(r):
    return sig3_plain(r) + "x" if r < 1000 else "{:,}".format(int(round(r))) + "x"


def ratio(cells, peer):
    mine = cells["profeta"].rate()
    theirs = cells[peer].rate() if peer in cells else None
    return mine / theirs if mine and theirs else None


def sort_key(name, cells, peers):
    """Worst first: rows where profeta failed, then the lowest ratio against the first peer
    (Jason when it ran), then the rows without that ratio."""
    bad = cells["profeta"].status is not None
    first = ratio(cells, peers[0]) if peers else None
    return (0 if bad else 1, first is None, first or 0.0, name)


def table(programs, cells, engines, quick):
    peers = [e for e in engines if e != "profeta"]
    header = ["program", "unit"]
    header += ["%s ops/s" % ENGINE_LABEL[e] for e in engines]
    header += ["profeta / %s" % ENGINE_LABEL[p] for p in peers]
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    order = sorted(programs, key=lambda p: sort_key(p.name, cells[p.name], peers))
    for program in order:
        row = cells[program.name]
        out = [program.name, program.unit]
        for engine in engines:
            cell = row[engine]
            rate = cell.rate()
            if rate:
                out.append("%s (%.2f s)" % (sig3(rate), cell.median_ns() / 1e9))
            elif cell.status:
                out.append(cell.status)
            else:
                out.append("-")  # interrupted before it ran
        for peer in peers:
            r = ratio(row, peer)
            out.append(ratio_text(r) if r else "-")
        lines.append("| " + " | ".join(out) + " |")
    return "\n".join(lines) + "\n"


def headline(programs, cells, engines, jason_missing):
    """The first line: the worst ratio against each peer."""
    parts = ["profeta / Jason: not measured (Jason is not built)"] if jason_missing else []
    for peer in [e for e in engines if e != "profeta"]:
        ratios = [(ratio(cells[p.name], peer), p.name) for p in programs]
        ratios = [(r, n) for r, n in ratios if r]
        if ratios:
            r, name = min(ratios)
            parts.append("profeta / %s %s (%s)" % (ENGINE_LABEL[peer], ratio_text(r), name))
        else:
            parts.append("profeta / %s: no ratio" % ENGINE_LABEL[peer])
    bad = [p.name for p in programs if cells[p.name]["profeta"].status is not None]
    text = "Worst ratio: " + "; ".join(parts) + "."
    if bad:
        text += " profeta failed or gave a wrong answer on: %s." % ", ".join(bad)
    return text


def first_line_of(command, stderr=False):
    try:
        result = subprocess.run(command, capture_output=True, text=True, cwd=ROOT)
    except OSError:
        return None
    out = ((result.stderr if stderr else result.stdout) or result.stdout or result.stderr).strip()
    return out.splitlines()[0] if result.returncode == 0 and out else None


def load_average():
    """The 1-minute load average, or None: other work on the machine skews the figures."""
    try:
        return float(Path("/proc/loadavg").read_text().split()[0])
    except (OSError, ValueError, IndexError):
        return None


def nproc():
    """What `nproc` prints: the processors this process may run on."""
    try:
        return len(os.sched_getaffinity(0))
    except (AttributeError, OSError):
        return os.cpu_count() or 0


def cpu_model():
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown CPU"


def repository_state(committed_only=False):
    """The short commit, and the top folders with uncommitted changes to tracked files (none
    with `committed_only`)."""
    commit = first_line_of(["git", "rev-parse", "--short", "HEAD"]) or "unknown"
    if committed_only:
        return commit, []
    try:
        status = subprocess.run(["git", "status", "--porcelain", "--untracked-files=no"],
                                capture_output=True, text=True, cwd=ROOT).stdout
    except OSError:
        status = ""
    dirty = sorted({"/".join(line[3:].split(" -> ")[-1].split("/")[:2])
                    for line in status.splitlines() if line.strip()})
    return commit, dirty


def header_lines(args, engines, profeta, profeta_version, how, python, jason, state, load, started_at, seconds):
    commit, dirty = state
    tree = commit if not dirty else "%s with uncommitted changes in %s" % (commit, ", ".join(dirty))
    lines = [
        "Measured %s (started %s UTC, took %d min) on %s, %d cores (nproc), %s%s; commit %s."
        % (started_at.strftime("%Y-%m-%d"), started_at.strftime("%H:%M"), round(seconds / 60),
           platform.machine(), nproc(), cpu_model(),
           "" if load is None else ", load average %.2f at the start" % load, tree),
    ]
    version = profeta_version
    if how == "cargo build":
        built = "%s, release build of the working tree (commit %s) made by this script" % (version, tree)
    elif how == "build-head":
        built = "%s, release build of commit %s (git archive, --build-head) made by this script" % (version, commit)
    else:
        # The script cannot tell what tree a given binary was built from.
        built = "%s, the binary %s given by PROFETA" % (version, os.environ.get("PROFETA"))
    engines_text = ["%s (`profeta run FILE %s`)" % (built, " ".join(PROFETA_LIMITS))]
    if "jason" in engines:
        engines_text.append(
            "Jason %s (%s, built %s with %s, JavaCC %s), run by bench/jason.sh on %s"
            % (jason.get("version", "?"), jason["jar"], jason.get("built", "?"),
               jason.get("javac", "javac ?"), jason.get("javacc", "?"), jason.get("java", "java ?")))
    if "python" in engines:
        engines_text.append(
            "python-agentspeak %s on %s (pyrun.py)"
            % (installed_agentspeak(python) or "?", first_line_of([str(python), "--version"]) or "Python ?"))
    lines.append("Engines: " + "; ".join(engines_text) + ".")
    lines.append(
        "ops/s = units of work / the median (of %d run%s%s) of the measured loop's elapsed_ns, "
        "which the program prints; that median in parentheses. Sizes per engine: SIZES in "
        "bench/compare.py%s. The engines' runs were interleaved, round by round."
        % (args.repeat, "" if args.repeat == 1 else "s",
           "; python-agentspeak's 'cannot run' and 'wrong answer' come from one run" if "python" in engines else "",
           " (--quick: small sizes, figures say little)" if args.quick else ""))
    return lines


def main(argv):
    args = parse_args(argv)
    args.programs = args.programs.resolve()
    started = time.monotonic()
    started_at = datetime.datetime.now(datetime.timezone.utc)
    engines = list(args.engines)
    pre_notes = []
    python = None
    if "python" in engines:
        check_programs(args.programs)
        python = ensure_venv(args.venv or default_venv())
    elif (args.programs / "count.asl").is_file():
        check_copies(args.programs)
    jason = None
    if "jason" in engines:
        jason, why = find_jason()
        if jason is None:
            engines.remove("jason")
            message = ("Jason is not built, so the table has no Jason column (bench/jason.sh "
                       "where says: %s)" % why.rstrip("."))
            say("NOTE: " + message)
            pre_notes.append(message)
    workdir_holder = tempfile.TemporaryDirectory(prefix="profeta-compare-")
    workdir = Path(workdir_holder.name)
    state = repository_state(committed_only=args.build_head)
    profeta, how = ensure_profeta(state[0] if args.build_head else None, workdir)
    profeta_version = first_line_of([str(profeta), "--version"]) or "profeta (version unknown)"
    say("profeta: %s; Jason: %s; python-agentspeak: %s"
        % (profeta, jason["jar"] if jason else "left out", python or "left out"))
    load = load_average()
    if load is not None and load > (os.cpu_count() or 1) / 2:
        say("note: the load average is %.2f on %d cores: other work will skew the figures"
            % (load, os.cpu_count() or 1))
    wanted = [p for p in PROGRAMS if not args.programs_wanted or p.name in args.programs_wanted]
    try:
        comparison = Comparison(args, profeta, python, workdir)
        comparison.notes.extend(pre_notes)
        cells, interrupted = measure(comparison, wanted, engines)
    finally:
        workdir_holder.cleanup()
    if not args.quick:
        for program in wanted:
            for engine in engines:
                cell = cells[program.name][engine]
                median = cell.median_ns()
                if median is None:
                    continue
                s = median / 1e9
                if s < MIN_SECONDS[engine] or s > MAX_SECONDS[engine]:
                    comparison.note(
                        "%s on %s: the measured loop lasted %.2f s (median), outside %g-%g s: "
                        "change its size in SIZES" % (program.name, ENGINE_LABEL[engine], s,
                                                      MIN_SECONDS[engine], MAX_SECONDS[engine]))
    seconds = time.monotonic() - started
    lines = header_lines(args, engines, profeta, profeta_version, how, python, jason, state, load, started_at,
                         seconds)
    if repository_state(committed_only=args.build_head) != state:
        comparison.note("the repository's %s changed during the run (it was %s at the build; "
                        "the table is of that build)"
                        % ("commit" if args.build_head else "commit or working tree", state[0]))
    text = "\n".join(lines) + "\n\n" + headline(wanted, cells, engines, "jason" in args.engines and jason is None) + "\n\n"
    text += table(wanted, cells, engines, args.quick)
    notes = comparison.notes + ["error: " + e for e in comparison.errors]
    if notes:
        text += "\nNotes:\n" + "".join("- %s\n" % n for n in notes)
    sys.stdout.write(text)
    sys.stdout.flush()
    if args.markdown:
        args.markdown.write_text(text)
        say("wrote %s" % args.markdown)
    say("took %.0f s" % seconds)
    if interrupted:
        return 130
    if comparison.errors:
        say("%d error%s:" % (len(comparison.errors), "" if len(comparison.errors) == 1 else "s"))
        for message in comparison.errors:
            say("  " + message)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
