#!/usr/bin/env python3
"""profeta and python-agentspeak, side by side.

Runs each reference benchmark program (count, churn, query, plans, plans_same, concurrent:
the Jason-dialect .asl files in ../shared/bench) on profeta (`profeta run FILE.asl`) and on
python-agentspeak 0.2.2 (through ../shared/bench/pyrun.py), checks that every run printed the
`done(...)` line a correct run prints at that size, and prints a Markdown table of the work each
engine did per second of its measured loop (the `elapsed_ns(N)` the program prints itself).

Each engine gets its own size (the bound of the program's measured loop, rewritten exactly as
bench/src/lib.rs does) so that one run takes roughly 1 to 10 seconds; profeta is also run once at
python-agentspeak's size, and both engines must print the same `done(...)` there.

Standard library only: the virtualenv it creates holds python-agentspeak alone.
"""

import argparse
import datetime
import json
import os
import platform
import re
import statistics
import subprocess
import sys
import tempfile
import time
import venv
from pathlib import Path

AGENTSPEAK_VERSION = "0.2.2"

ROOT = Path(__file__).resolve().parent.parent


class Program:
    """One reference program: its loop knob (as in bench/src/lib.rs), its unit of work, and the
    sizes each engine runs it at (full and --quick)."""

    def __init__(self, name, knob, unit, python, profeta, quick_python, quick_profeta):
        self.name = name
        self.knob = knob
        self.unit = unit
        self.sizes = {
            False: {"python": python, "profeta": profeta},
            True: {"python": quick_python, "profeta": quick_profeta},
        }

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
        if self.name in ("plans", "plans_same"):
            return size * 1000
        if self.name == "concurrent":
            return size * 10
        return size

    def expected_done(self, size):
        """The `done(...)` line a correct run at `size` prints, without spaces
        (bench/src/lib.rs, `Bench::expected_done`)."""
        if self.name == "query":
            total = sum(3 * (c % 10000) for c in range(size))
            return "done(query,%d,%d)" % (size, total)
        if self.name == "concurrent":
            return "done(concurrent,[%s])" % ",".join([str(size)] * 10)
        return "done(%s,%d)" % (self.name, size)


# Sizes: python-agentspeak does about 40,000 plan executions/s on count, 19,000 iterations/s on
# churn, 55 on query, 97,000 plan executions/s on plans, 850 on plans_same and ~45,000 on
# concurrent; profeta about 2,000,000/s on count, 550,000 iterations/s on query and 2,000,000
# plan executions/s on plans_same (2026-12). Each full size aims at 1-4 s a run; raise
# profeta's as it gets faster.
PROGRAMS = [
    Program("count", "I < ", "plan executions", 120_000, 5_000_000, 2_000, 20_000),
    Program("churn", "C < ", "iterations", 60_000, 2_000_000, 2_000, 20_000),
    Program("query", "C < ", "iterations", 150, 1_000_000, 10, 1_000),
    Program("plans", "R < ", "plan executions", 300, 5_000, 5, 20),
    Program("plans_same", "R < ", "plan executions", 3, 3_000, 1, 20),
    Program("concurrent", "K < ", "plan executions", 15_000, 500_000, 200, 2_000),
]
BY_NAME = {p.name: p for p in PROGRAMS}

ENGINE_LABEL = {"profeta": "profeta", "python": "python-agentspeak"}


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
Runs the reference benchmark programs (count, churn, query, plans, plans_same, concurrent) on
profeta and on python-agentspeak %s, and prints a Markdown table: program, unit of work, the
work each engine did, its operations per second (work / the median elapsed_ns of the measured
loop, as the program prints it), and the ratio profeta / python-agentspeak.

What it does, in order:
  1. finds the programs and pyrun.py in --programs (default ../shared/bench beside the
     repository) and warns if bench/programs/*.asl are no longer copies of them;
  2. creates a virtualenv in ${XDG_CACHE_HOME:-~/.cache}/profeta/bench-venv (or --venv) and
     installs agentspeak==%s from PyPI into it, unless it is there already;
  3. builds profeta (cargo build --release -p profeta-host --bin profeta, in the target dir
     cargo reports, so CARGO_TARGET_DIR is respected), unless the environment variable
     PROFETA names an already-built profeta binary;
  4. for each program, sets its loop bound (the number after the knob, e.g. `I < ` in
     count.asl) to a size chosen per engine so that a run takes roughly 1-10 s, runs it
     --repeat times on each engine and once more on profeta at python-agentspeak's size, and
     checks every run's done(...) line against what a correct run prints at that size (and
     that both engines print the same one at the same size).

A failed run (non-zero exit, timeout, no elapsed_ns or done line) or a wrong done(...) is
reported on stderr with the program, the engine and the tail of its stderr; the other rows are
still measured and printed, and the exit code is then 1. Progress goes to stderr, the table to
stdout. Exit code 2: a setup problem (no programs, no virtualenv, no profeta).
"""
        % (AGENTSPEAK_VERSION, AGENTSPEAK_VERSION),
        epilog="""\
environment:
  PROFETA          an already-built profeta binary to measure (no cargo build)
  CARGO_TARGET_DIR where cargo builds profeta when PROFETA is not set
  XDG_CACHE_HOME   the cache folder that holds profeta/bench-venv (default ~/.cache)

examples:
  bench/compare.sh --quick
  PROFETA=target/release/profeta bench/compare.sh --repeat 5 --markdown /tmp/compare.md
  bench/compare.sh query plans_same""",
    )
    parser.add_argument(
        "programs_wanted",
        nargs="*",
        metavar="PROGRAM",
        help="run only these programs (default: all six, in the order above)",
    )
    parser.add_argument(
        "--programs",
        metavar="DIR",
        type=Path,
        default=ROOT.parent / "shared" / "bench",
        help="the folder with the .asl programs and pyrun.py (default: ../shared/bench "
        "relative to the repository root)",
    )
    parser.add_argument(
        "--repeat",
        metavar="N",
        type=int,
        default=3,
        help="runs per program and engine; the table shows the median (default: 3)",
    )
    parser.add_argument(
        "--quick",
        action="store_true",
        help="small sizes for both engines (runs of a fraction of a second; the whole script "
        "takes well under a minute): checks that everything works, measures little",
    )
    parser.add_argument(
        "--markdown",
        metavar="FILE",
        type=Path,
        help="also write the table to FILE, after a line giving the date, the machine, the "
        "profeta commit and the python-agentspeak and Python versions",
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
    args = parser.parse_args(argv)
    unknown = [n for n in args.programs_wanted if n not in BY_NAME]
    if unknown:
        parser.error(
            "unknown program %s: the programs are %s"
            % (", ".join(unknown), ", ".join(p.name for p in PROGRAMS))
        )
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
            "python-agentspeak runs need ../shared/bench/pyrun.py (and the .asl programs beside "
            "it), and %s has no pyrun.py; pass --programs DIR to name the folder that does"
            % programs_dir
        )
    copies = ROOT / "bench" / "programs"
    if not copies.is_dir():
        say("warning: %s does not exist, so its copies of the programs cannot be checked" % copies)
        return
    theirs = {p.name for p in programs_dir.glob("*.asl")}
    # bench/programs also holds programs of its own (programs/expected.md), which have no
    # original: only the reference programs' copies are checked.
    reference = {program.name + ".asl" for program in PROGRAMS}
    ours = {p.name for p in copies.glob("*.asl")} & (reference | theirs)
    for name in sorted(theirs | ours):
        if name not in ours:
            say("warning: %s is not copied in %s" % (programs_dir / name, copies))
        elif name not in theirs:
            say("warning: %s has no original in %s" % (copies / name, programs_dir))
        elif (copies / name).read_bytes() != (programs_dir / name).read_bytes():
            say(
                "warning: %s differs from %s (this comparison runs the latter)"
                % (copies / name, programs_dir / name)
            )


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


def ensure_profeta():
    """The profeta binary: $PROFETA if set, else a fresh release build."""
    given = os.environ.get("PROFETA")
    if given:
        binary = Path(given)
        if not (binary.is_file() and os.access(binary, os.X_OK)):
            fail_setup("PROFETA=%s is not an executable file" % given)
        return binary.resolve(), "PROFETA"
    try:
        say("building profeta: cargo build --release -p profeta-host --bin profeta")
        build = ["cargo", "build", "--release", "-p", "profeta-host", "--bin", "profeta"]
        if subprocess.run(build, cwd=ROOT, stdout=sys.stderr).returncode != 0:
            fail_setup("the build of profeta failed (set PROFETA to measure a binary built before)")
        metadata = subprocess.run(
            ["cargo", "metadata", "--format-version", "1", "--no-deps"],
            cwd=ROOT, capture_output=True, text=True, check=True,
        )
    except FileNotFoundError:
        fail_setup("cargo is not on PATH: install rustup (https://rustup.rs) or set PROFETA")
    except subprocess.CalledProcessError as error:
        fail_setup("cargo metadata failed: %s" % error.stderr.strip())
    target = Path(json.loads(metadata.stdout)["target_directory"])
    binary = target / "release" / ("profeta.exe" if os.name == "nt" else "profeta")
    if not binary.is_file():
        fail_setup("cargo built profeta but %s is not there" % binary)
    return binary, "cargo build"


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
    return "\n".join("    | " + l for l in kept) if kept else "    | (nothing)"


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
    """Runs one engine on one file: (elapsed_ns, done, number of done lines), or RunError."""
    started = time.monotonic()
    try:
        result = subprocess.run(command, cwd=cwd, capture_output=True, text=True, timeout=timeout)
    except subprocess.TimeoutExpired as expired:
        err = expired.stderr or b""
        err = err.decode(errors="replace") if isinstance(err, bytes) else err
        raise RunError("timed out after %g s" % timeout, "; the tail of its stderr:\n" + tail(err))
    except OSError as error:
        raise RunError("could not start %s: %s" % (command[0], error))
    wall = time.monotonic() - started
    where = result.stderr if result.stderr.strip() else result.stdout
    which = "stderr" if result.stderr.strip() else "stdout (stderr was empty)"
    if result.returncode != 0:
        raise RunError(
            "exited with code %d after %.1f s" % (result.returncode, wall),
            "; the tail of its %s:\n%s" % (which, tail(where)),
        )
    elapsed, done, dones = parse_output(result.stdout)
    missing = [what for what, v in (("elapsed_ns(...)", elapsed), ("done(...)", done)) if v is None]
    if missing:
        raise RunError(
            "printed no %s line (exit code 0, %.1f s)" % (" and no ".join(missing), wall),
            "; the tail of its %s:\n%s" % (which, tail(where)),
        )
    return elapsed, done, dones


class Measured:
    """One engine's runs of one program at one size."""

    def __init__(self, size):
        self.size = size
        self.elapsed = []
        self.done = None
        self.error = None  # "failed" or "wrong done" once something went wrong

    def median_ns(self):
        return statistics.median(self.elapsed) if self.elapsed and not self.error else None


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

    def command(self, engine, path):
        if engine == "profeta":
            # No cycle limit worth the name: the program ends with .stopMAS, the timeout guards.
            return [str(self.profeta), "run", str(path), "--max-cycles", "1000000000000000"]
        return [str(self.python), str(self.args.programs / "pyrun.py"), str(path)]

    def measure(self, program, text, engine, size, repeat):
        measured = Measured(size)
        try:
            source = program.source(text, size)
        except ValueError as error:
            measured.error = "failed"
            self.error("%s, %s: %s" % (program.name, ENGINE_LABEL[engine], error))
            return measured
        # The file keeps the program's name: python-agentspeak names the agent after it.
        folder = self.workdir / ("%s-%s-%d" % (engine, program.name, size))
        folder.mkdir(exist_ok=True)
        path = folder / (program.name + ".asl")
        path.write_text(source)
        expected = program.expected_done(size)
        for i in range(repeat):
            say(
                "%s on %s, size %s (%s %s), run %d/%d"
                % (program.name, ENGINE_LABEL[engine], "{:,}".format(size),
                   "{:,}".format(program.work(size)), program.unit, i + 1, repeat)
            )
            try:
                elapsed, done, dones = run_once(self.command(engine, path), folder, self.args.timeout)
            except RunError as error:
                measured.error = "failed"
                self.error(
                    "%s on %s at size %d: %s" % (program.name, ENGINE_LABEL[engine], size, error.message),
                    error.details,
                )
                return measured
            if done != expected:
                measured.error = "wrong done"
                self.error(
                    "%s on %s at size %d printed a wrong result: expected %s, got %s"
                    % (program.name, ENGINE_LABEL[engine], size, expected, done)
                )
                return measured
            if dones > 1:
                note = "%s on %s printed %d done(...) lines (the first is checked)" % (
                    program.name, ENGINE_LABEL[engine], dones)
                if note not in self.notes:
                    self.notes.append(note)
                    say("note: " + note)
            measured.done = done
            measured.elapsed.append(elapsed)
            say(
                "  elapsed %.3f s, %s %s/s"
                % (elapsed / 1e9, sig3(program.work(size) / (elapsed / 1e9)), program.unit)
            )
        return measured

    def row(self, program):
        sizes = program.sizes[self.args.quick]
        repeat = self.args.repeat
        try:
            text = (self.args.programs / (program.name + ".asl")).read_text()
        except OSError as error:
            self.error("%s: cannot read the program: %s" % (program.name, error))
            failed = Measured(0)
            failed.error = "failed"
            return program, failed, failed
        python = self.measure(program, text, "python", sizes["python"], repeat)
        profeta = self.measure(program, text, "profeta", sizes["profeta"], repeat)
        # Same size, same answer: profeta once at python-agentspeak's size.
        if sizes["profeta"] != sizes["python"]:
            same = self.measure(program, text, "profeta", sizes["python"], 1)
            if same.done is not None and python.done is not None and same.done != python.done:
                self.error(
                    "%s at size %d: profeta printed %s, python-agentspeak %s"
                    % (program.name, sizes["python"], same.done, python.done)
                )
        return program, profeta, python


# ---------------------------------------------------------------------------------------------
# the table


def sig3(x):
    """`x` to three significant figures, with thousands separators."""
    if x == 0:
        return "0"
    rounded = float("%.3g" % x)
    if rounded >= 100:
        return "{:,}".format(int(round(rounded)))
    return "%#.3g" % rounded  # 10.0, not 10


def table(rows):
    header = ["program", "unit of work", "profeta work", "profeta ops/s", "python work",
              "python-agentspeak ops/s", "ratio (profeta / python)"]
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    for program, profeta, python in rows:
        cells = [program.name, program.unit]
        rates = []
        for m in (profeta, python):
            work = program.work(m.size)
            median = m.median_ns()
            rate = work / (median / 1e9) if median else None
            rates.append(rate)
            cells.append("{:,}".format(work) if m.size else "-")
            cells.append(sig3(rate) if rate else (m.error or "-"))
        cells.append(sig3(rates[0] / rates[1]) if all(rates) else "-")
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"


def first_line_of(command):
    try:
        result = subprocess.run(command, capture_output=True, text=True, cwd=ROOT)
    except OSError:
        return None
    out = (result.stdout or result.stderr).strip()
    return out.splitlines()[0] if result.returncode == 0 and out else None


def load_average():
    """The 1-minute load average, or None: other work on the machine skews the figures."""
    try:
        return float(Path("/proc/loadavg").read_text().split()[0])
    except (OSError, ValueError, IndexError):
        return None


def header_line(args, profeta, how, python, load):
    date = datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d")
    cpu = "unknown CPU"
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    commit = first_line_of(["git", "rev-parse", "--short", "HEAD"]) or "unknown"
    if first_line_of(["git", "status", "--porcelain", "--untracked-files=no"]):
        commit += " with uncommitted changes"
    if how == "cargo build":
        built = "profeta %s, built by this script" % commit
    else:
        # The script cannot tell what tree a given binary was built from.
        built = "profeta binary %s given by PROFETA (the repository is at %s)" % (profeta, commit)
    python_version = first_line_of([str(python), "--version"]) or "Python ?"
    load = "" if load is None else " (load average %.2f at the start)" % load
    return (
        "Measured %s on %s, %s, %d cores%s; %s; python-agentspeak %s on %s; "
        "median of %d run%s per engine and program%s."
        % (date, platform.machine(), cpu, os.cpu_count() or 0, load, built,
           installed_agentspeak(python) or "?", python_version, args.repeat,
           "" if args.repeat == 1 else "s", ", --quick sizes" if args.quick else "")
    )


def main(argv):
    args = parse_args(argv)
    args.programs = args.programs.resolve()
    started = time.monotonic()
    check_programs(args.programs)
    python = ensure_venv(args.venv or default_venv())
    profeta, how = ensure_profeta()
    say("profeta: %s; python-agentspeak: %s" % (profeta, python))
    load = load_average()
    if load is not None and load > (os.cpu_count() or 1) / 2:
        say("note: the load average is %.2f on %d cores: other work will skew the figures"
            % (load, os.cpu_count() or 1))
    wanted = [p for p in PROGRAMS if not args.programs_wanted or p.name in args.programs_wanted]
    rows, interrupted = [], False
    with tempfile.TemporaryDirectory(prefix="profeta-compare-") as workdir:
        comparison = Comparison(args, profeta, python, Path(workdir))
        for program in wanted:
            try:
                rows.append(comparison.row(program))
            except KeyboardInterrupt:
                say("interrupted: the table has the programs measured so far")
                interrupted = True
                break
            except Exception as error:  # a bug here must not lose the other rows
                comparison.error("%s: %s: %s" % (program.name, type(error).__name__, error))
                failed = Measured(0)
                failed.error = "failed"
                rows.append((program, failed, failed))
    text = table(rows)
    sys.stdout.write(text)
    sys.stdout.flush()
    if args.markdown:
        args.markdown.write_text(header_line(args, profeta, how, python, load) + "\n\n" + text)
        say("wrote %s" % args.markdown)
    for note in comparison.notes:
        say("note: " + note)
    say("took %.0f s" % (time.monotonic() - started))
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
