#!/usr/bin/env bash
# Jason 3.2.2 as a reference peer for profeta's benchmark programs: builds Jason from a source
# checkout into a cache directory outside this repository, and runs one AgentSpeak program with
# that build, printing the program's output on stdout as profeta does. `bench/jason.sh --help`
# explains everything. Nothing of Jason is kept in the repository.
set -uo pipefail

prog=jason.sh
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
repo=$(cd "$here/.." && pwd)
jason_dir=${PROFETA_JASON_DIR:-${XDG_CACHE_HOME:-$HOME/.cache}/profeta/jason}
# The JSON API Jason compiles and runs against (Debian's libjsonp-java); a space-separated list.
json_jars=${PROFETA_JSON_JARS:-/usr/share/java/javax.json-api.jar /usr/share/java/javax.json.jar}
default_timeout=300
cleanup=""  # a directory removed on exit

usage() {
    cat <<EOF
bench/jason.sh: build Jason 3.2.2 from source and run one AgentSpeak program with it.

Usage:
  bench/jason.sh build JASON_SRC
  bench/jason.sh run [--timeout SECS] [--raw] [--keep] [--java-opt OPT]... FILE.asl [JASON_ARG]...
  bench/jason.sh where
  bench/jason.sh --help

build JASON_SRC
  Compiles Jason from JASON_SRC, a checkout of the public jason-lang/jason repository at tag
  v3.2.2 (the directory holding jason-interpreter/; an older tree with src/main/ at its top
  works too). Steps: JavaCC turns the two grammars (src/main/javacc/**/*.jj) into Java; javac
  --release 17 compiles every source except jason/infra/jade/** (JADE is not packaged) against
  Debian's javax.json jars; src/main/resources is copied next to the classes; the lot becomes
  jason.jar (Main-Class jason.infra.local.RunLocalMAS). The build goes to
    \$PROFETA_JASON_DIR   (now: $jason_dir)
  default \${XDG_CACHE_HOME:-~/.cache}/profeta/jason; it must be outside this repository. A
  failed build leaves a previous one in place. Takes about 20 s.
  It installs nothing. It needs, and names the Debian packages for when they are missing:
    javac, jar, java >= 17   openjdk-17-jdk-headless (or any newer JDK)
    javacc                   javacc
    /usr/share/java/javax.json{,-api}.jar   libjsonp-java
                             (elsewhere: \$PROFETA_JSON_JARS, the JSON API and an
                             implementation, e.g. javax.json 1.1, space-separated)

run FILE.asl [JASON_ARG]...
  Runs the program in FILE.asl (or '-' for standard input) as the only agent of a MAS, with the
  build above: it writes NAME.mas2j ("MAS NAME { agents: NAME NAME.asl; }", NAME from the file
  name) and a java.util.logging configuration (ConsoleHandler, jason.runtime.MASConsoleLogFormatter,
  level INFO) into a fresh temporary directory, and there runs
    java -Duser.home=TMP [OPT...] -cp jason.jar:JSON_JARS jason.infra.local.RunLocalMAS \\
        NAME.mas2j --no-net --log-conf logging.properties [JASON_ARG...]
  Jason prints everything (.print included) on stderr as "[NAME] text"; this prints each such
  line on stdout without the "[NAME] " prefix, in Jason's order. Jason's warnings and errors
  about the agent (no applicable plan, parse errors) carry the same prefix, so they appear on
  stdout too. Lines with no agent prefix (a JVM error, a stack trace's tail, Jason's own start-up
  messages) go to stderr.
    --timeout SECS   kill the JVM after SECS seconds of wall time (default $default_timeout). A
                     program that never calls .stopMAS keeps Jason's JVM alive; it is killed
                     (TERM, then KILL 5 s later) and the run fails with status 124.
    --raw            print Jason's lines unchanged (prefixes kept) on stdout.
    --keep           keep the temporary directory and print its path on stderr.
    --java-opt OPT   one more JVM option (repeatable), e.g. --java-opt -Xss16m. Also taken from
                     \$JASON_JAVA_OPTS (split on spaces).
  The program must end with .stopMAS. Jason's start-up takes about 0.5 s.

where
  Prints the build directory and the version of the build there (or fails if there is none).

Exit status: 0 on a run that stopped by itself with status 0; 124 on a timeout; 3 when Jason
cannot load the program (a syntax error: the JVM is stopped at once rather than at the timeout,
since Jason would go on running with no agent); 2 on a usage error, a missing build or a
missing tool; otherwise the JVM's own non-zero status (or 1).

Examples:
  bench/jason.sh build /work/scratch/jason/src-v3.2.2
  bench/jason.sh run bench/programs/count.asl
  bench/jason.sh run --timeout 60 --java-opt -Xmx2g bench/programs/fib.asl
  PROFETA_JASON_DIR=/tmp/jason bench/jason.sh build ~/src/jason   # a build elsewhere
EOF
}

die() { # status message...
    local status=$1; shift
    echo "$prog: $*" >&2
    exit "$status"
}

java_major() { # command -> major version of `command -version`, or empty
    # `java -version`: openjdk version "17.0.15" ...; `javac -version`: javac 17.0.15
    "$1" -version 2>&1 | sed -n -e 's/.*version "\([0-9][0-9]*\).*/\1/p' -e 's/^javac \([0-9][0-9]*\).*/\1/p' | head -1
}

inside_repo() { # path -> 0 when path is inside this repository
    local p
    p=$(realpath -m "$1")
    case "$p/" in "$repo"/*) return 0 ;; esac
    return 1
}

check_tools() { # run|build
    local missing=() pkgs=() tool major
    local need=(java)
    [ "$1" = build ] && need=(java javac jar)
    for tool in "${need[@]}"; do
        if ! command -v "$tool" >/dev/null; then
            missing+=("$tool (not on PATH)")
        else
            major=$(java_major "$tool")
            if [ "$tool" != jar ] && { [ -z "$major" ] || [ "$major" -lt 17 ]; }; then
                missing+=("$tool >= 17 (found version ${major:-unknown})")
            fi
        fi
    done
    [ ${#missing[@]} -gt 0 ] && pkgs+=("openjdk-17-jdk-headless")
    if [ "$1" = build ] && ! command -v javacc >/dev/null; then
        missing+=("javacc (not on PATH)")
        pkgs+=("javacc")
    fi
    local jar json_missing=0
    for jar in $json_jars; do
        if [ ! -r "$jar" ]; then
            missing+=("$jar")
            json_missing=1
        fi
    done
    [ $json_missing = 1 ] && pkgs+=("libjsonp-java")
    if [ ${#missing[@]} -gt 0 ]; then
        echo "$prog: missing: ${missing[*]}" >&2
        echo "$prog: install the Debian packages: apt-get install ${pkgs[*]}" >&2
        exit 2
    fi
}

cmd_build() {
    [ $# -eq 1 ] || die 2 "usage: bench/jason.sh build JASON_SRC (see --help)"
    local src=$1 main ver
    [ -d "$src" ] || die 2 "build: $src is not a directory"
    src=$(cd "$src" && pwd)
    if [ -d "$src/jason-interpreter/src/main/javacc" ]; then
        main=$src/jason-interpreter/src/main
    elif [ -d "$src/src/main/javacc" ]; then
        main=$src/src/main
    else
        die 2 "build: $src is not a Jason source tree (no jason-interpreter/src/main/javacc)"
    fi
    ver=$(sed -n 's/^jasonVersion *= *//p' "$src/gradle.properties" 2>/dev/null | tr -d '\r')
    if [ "$ver" != "3.2.2" ]; then
        echo "$prog: warning: $src is Jason '${ver:-unknown}', not 3.2.2 (tag v3.2.2); building it anyway" >&2
    fi
    inside_repo "$jason_dir" && die 2 "build: the build directory $jason_dir is inside the repository $repo; set PROFETA_JASON_DIR to a directory outside it"
    check_tools build

    mkdir -p "$jason_dir" || die 2 "build: cannot create $jason_dir"
    work=$(mktemp -d "$jason_dir/build.XXXXXX") || die 2 "build: cannot create a work directory in $jason_dir"
    cleanup=$work
    trap 'rm -rf "$cleanup"' EXIT
    mkdir -p "$work/gen" "$work/classes"

    echo "$prog: building Jason ${ver:-?} from $src into $jason_dir" >&2
    local jj rel out
    while IFS= read -r jj; do
        rel=${jj#"$main/javacc/"}
        out=$work/gen/$(dirname "$rel")
        mkdir -p "$out"
        if ! javacc -OUTPUT_DIRECTORY="$out" "$jj" >"$work/javacc.log" 2>&1; then
            cat "$work/javacc.log" >&2
            die 1 "build: javacc failed on $jj"
        fi
    done < <(find "$main/javacc" -name '*.jj' | sort)

    { find "$main/java" -name '*.java' -not -path '*/jason/infra/jade/*'; find "$work/gen" -name '*.java'; } \
        | sort >"$work/sources.txt"
    local cp
    cp=$(echo $json_jars | tr ' ' ':')
    if ! javac --release 17 -nowarn -encoding UTF-8 -cp "$cp" -d "$work/classes" @"$work/sources.txt" \
        >"$work/javac.log" 2>&1; then
        grep -v '^Note: ' "$work/javac.log" | head -60 >&2
        die 1 "build: javac failed ($(wc -l <"$work/sources.txt") sources; full log above, first 60 lines)"
    fi
    if [ -d "$main/resources" ]; then
        cp -r "$main/resources/." "$work/classes/" || die 1 "build: cannot copy $main/resources"
    fi
    local commit=""
    commit=$(git -C "$src" rev-parse HEAD 2>/dev/null || true)
    printf 'Manifest-Version: 1.0\nMain-Class: jason.infra.local.RunLocalMAS\nClass-Path: %s\n\nName: jason/util/\nSpecification-Title: Jason Language\nSpecification-Version: %s\n' \
        "$json_jars" "${ver:-unknown}" >"$work/manifest.txt"
    jar cfm "$work/jason.jar" "$work/manifest.txt" -C "$work/classes" . || die 1 "build: jar failed"
    {
        echo "version=${ver:-unknown}"
        echo "source=$src"
        [ -n "$commit" ] && echo "commit=$commit"
        echo "built=$(date -u +%Y-%m-%dT%H:%M:%SZ)"
        echo "javac=$(javac -version 2>&1)"
        echo "javacc=$(javacc 2>&1 | sed -n 's/.*Version \([^ ]*\).*/\1/p' | head -1)"
        echo "sources=$(wc -l <"$work/sources.txt")"
    } >"$work/BUILD-INFO"
    mv -f "$work/jason.jar" "$jason_dir/jason.jar" && mv -f "$work/BUILD-INFO" "$jason_dir/BUILD-INFO" \
        || die 1 "build: cannot move the jar into $jason_dir"
    echo "$prog: built $jason_dir/jason.jar ($(sed -n 's/^sources=//p' "$jason_dir/BUILD-INFO") sources)" >&2
}

need_build() {
    [ -r "$jason_dir/jason.jar" ] || die 2 "Jason is not built in $jason_dir: run bench/jason.sh build JASON_SRC (a checkout of jason-lang/jason at tag v3.2.2), or set PROFETA_JASON_DIR"
}

cmd_where() {
    need_build
    echo "$jason_dir/jason.jar"
    cat "$jason_dir/BUILD-INFO" 2>/dev/null
}

cmd_run() {
    local timeout=$default_timeout raw=0 keep=0
    local java_opts=()
    if [ -n "${JASON_JAVA_OPTS:-}" ]; then
        read -r -a java_opts <<<"$JASON_JAVA_OPTS"
    fi
    while [ $# -gt 0 ]; do
        case $1 in
            --timeout) [ $# -ge 2 ] || die 2 "run: --timeout needs SECS"; timeout=$2; shift 2 ;;
            --timeout=*) timeout=${1#--timeout=}; shift ;;
            --raw) raw=1; shift ;;
            --keep) keep=1; shift ;;
            --java-opt) [ $# -ge 2 ] || die 2 "run: --java-opt needs OPT"; java_opts+=("$2"); shift 2 ;;
            --java-opt=*) java_opts+=("${1#--java-opt=}"); shift ;;
            --help|-h) usage; exit 0 ;;
            --) shift; break ;;
            -?*) die 2 "run: unknown option $1 (see --help)" ;;
            *) break ;;
        esac
    done
    [ $# -ge 1 ] || die 2 "usage: bench/jason.sh run [options] FILE.asl [JASON_ARG]... (see --help)"
    [[ $timeout =~ ^[0-9]+([.][0-9]+)?$ ]] && [ "$timeout" != 0 ] || die 2 "run: --timeout wants a positive number of seconds, not '$timeout'"
    local file=$1; shift
    if [ "$file" != - ]; then
        [ -f "$file" ] || die 2 "run: no such file: $file"
        [ -r "$file" ] || die 2 "run: cannot read $file"
    fi
    need_build
    check_tools run
    command -v timeout >/dev/null || die 2 "run: the 'timeout' command (coreutils) is required"

    # Jason's agent names are [a-z][a-zA-Z0-9_]*.
    local name
    if [ "$file" = - ]; then name=stdin; else name=$(basename "$file" .asl); fi
    name=$(printf '%s' "$name" | tr -c 'a-zA-Z0-9_' '_')
    [[ $name =~ ^[a-z] ]] || name="ag_$name"

    tmp=$(mktemp -d "${TMPDIR:-/tmp}/profeta-jason.XXXXXX") || die 2 "run: cannot create a temporary directory"
    if [ $keep = 1 ]; then
        echo "$prog: keeping $tmp" >&2
    else
        cleanup=$tmp
        trap 'rm -rf "$cleanup"' EXIT
    fi
    if [ "$file" = - ]; then cat >"$tmp/$name.asl"; else cp "$file" "$tmp/$name.asl"; fi
    echo "MAS $name { agents: $name $name.asl; }" >"$tmp/$name.mas2j"
    cat >"$tmp/logging.properties" <<'EOF'
handlers = java.util.logging.ConsoleHandler
.level = INFO
java.util.logging.ConsoleHandler.level = INFO
java.util.logging.ConsoleHandler.formatter = jason.runtime.MASConsoleLogFormatter
java.level = OFF
javax.level = OFF
sun.level = OFF
EOF
    mkdir -p "$tmp/home"

    local cp
    cp="$jason_dir/jason.jar:$(echo $json_jars | tr ' ' ':')"
    # The JVM runs in its own directory; its stderr (where Jason prints) and stdout go through
    # one pipe, in order, to the filter. timeout kills it (TERM, then KILL) when it overstays.
    local status
    (
        cd "$tmp" || exit 2
        echo "$BASHPID" >"$tmp/pid"
        exec timeout --kill-after=5 "$timeout" java -Duser.home="$tmp/home" "${java_opts[@]}" -cp "$cp" \
            jason.infra.local.RunLocalMAS "$name.mas2j" --no-net --log-conf logging.properties "$@" 2>&1 </dev/null
    ) | {
        local prefix="[$name] " line
        while IFS= read -r line || [ -n "$line" ]; do
            if [ $raw = 1 ]; then
                printf '%s\n' "$line"
            elif [[ $line == "$prefix"* ]]; then
                printf '%s\n' "${line#"$prefix"}"
            else
                printf '%s\n' "$line" >&2
            fi
            # The agent could not be created (a syntax error, most often): Jason goes on
            # running a MAS with no agent, so stop it now rather than at the timeout. The
            # rest of the message (what the parser expected) still comes through the pipe.
            if [[ $line == *"] as2j: error parsing"* || $line == *"] Error creating agent $name"* ]]; then
                touch "$tmp/load-failed"
                kill -TERM "$(cat "$tmp/pid")" 2>/dev/null
            fi
        done
    }
    status=${PIPESTATUS[0]}
    [ -e "$tmp/load-failed" ] && die 3 "run: Jason could not load $file (its message is above)"
    case $status in
        0) return 0 ;;
        124|137) die 124 "run: Jason did not stop within ${timeout} s and was killed (does the program end with .stopMAS? a StackOverflowError in the agent's thread also leaves the JVM running)" ;;
        *) die "$status" "run: the JVM exited with status $status" ;;
    esac
}

[ $# -ge 1 ] || die 2 "usage: bench/jason.sh build JASON_SRC | run [options] FILE.asl [JASON_ARG]... | where (see --help)"
case $1 in
    build) shift; cmd_build "$@" ;;
    run) shift; cmd_run "$@" ;;
    where) shift; cmd_where ;;
    --help|-h|help) usage ;;
    *) die 2 "unknown command '$1' (see --help)" ;;
esac
