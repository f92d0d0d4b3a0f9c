#!/usr/bin/env bash
# Instructions the engine executes per unit of work on each benchmark program, counted by
# callgrind: unlike a wall clock, the count does not drift with the machine, so it is the fair
# A/B between two versions of the engine (docs/performance.md, "What each change bought").
#
# Each program runs twice, at its size and at twice that; the difference, divided by the extra
# work, leaves out start-up, parsing and setup. (The engine bench also runs each program at a
# tenth of its size, as its baseline: 1.1 times the work per run, counted in.)
#
#   bench/instructions.sh [PROGRAM...]    default: all seventeen
#   bench/instructions.sh --scaling       the scaling series instead (instructions per
#                                         loop iteration at each size, and the ratio to
#                                         the smallest): flat costs, without the drift
set -euo pipefail

case "${1:-}" in
-h | --help)
    sed -n '2,13p' "$0" | sed 's/^# \{0,1\}//'
    exit 0
    ;;
esac
if ! command -v valgrind >/dev/null; then
    echo "instructions: valgrind is required (apt install valgrind)" >&2
    exit 2
fi

cd "$(dirname "${BASH_SOURCE[0]}")/.."
export CARGO_PROFILE_BENCH_DEBUG=line-tables-only

# Builds bench NAME of profeta-bench and prints the path of its executable.
bench_binary() {
    local built
    built=$(cargo bench -p profeta-bench --bench "$1" --no-run --message-format=json 2>/dev/null |
        python3 -c 'import json, sys
for line in sys.stdin:
    m = json.loads(line)
    if m.get("reason") == "compiler-artifact" and m["target"]["name"] == sys.argv[1] and m.get("executable"):
        print(m["executable"])' "$1")
    if [ -z "$built" ]; then
        echo "instructions: could not build the $1 bench (cargo bench -p profeta-bench --bench $1)" >&2
        exit 1
    fi
    echo "$built"
}

# The scaling series (bench/benches/scaling.rs, `--one`): each point at two loop counts.
if [ "${1:-}" = "--scaling" ]; then
    scaling=$(bench_binary scaling)
    refs() { valgrind --tool=callgrind --callgrind-out-file=/dev/null "$scaling" --one "$@" 2>&1 |
        sed -n 's/.*refs: *\([0-9,]*\).*/\1/p' | tr -d ,; }
    for series in distinct functor same any; do
        case $series in
        distinct | functor) sizes="10 100 1000 10000" ;;
        *) sizes="10 100 1000 10000 100000" ;;
        esac
        printf '\n%-9s %8s %22s %8s\n' "$series" size instructions/iteration "vs $(echo $sizes | cut -d' ' -f1)"
        first=""
        for n in $sizes; do
            a=$(refs "$series" "$n" 20000)
            b=$(refs "$series" "$n" 40000)
            per=$(( (b - a) / 20000 ))
            first=${first:-$per}
            printf '%-9s %8s %22s %7sx\n' "" "$n" "$per" "$(python3 -c "print(f'{$per / $first:.2f}')")"
        done
    done
    exit 0
fi

# Sizes that keep one callgrind run to a few seconds.
declare -A size=([count]=20000 [churn]=20000 [query]=12000 [plans]=20 [plans_same]=3 [concurrent]=2000
    [findall_rules]=20 [fib]=10 [failure]=2000 [rules_list]=100 [belief_chain]=500 [alternatives]=5000
    [intentions200]=50 [grid]=2 [loops]=50 [testgoals]=5000 [strings]=500)
all=(count churn query plans plans_same concurrent findall_rules fib failure rules_list belief_chain
    alternatives intentions200 grid loops testgoals strings)
programs=("$@")
[ ${#programs[@]} -gt 0 ] || programs=("${all[@]}")
for program in "${programs[@]}"; do
    if [ -z "${size[$program]:-}" ]; then
        echo "instructions: unknown program \`$program\` (${all[*]})" >&2
        exit 2
    fi
done

binary=$(bench_binary engine)


# Instructions executed by one run, and the work it did at the given size.
run() {
    local out
    out=$(valgrind --tool=callgrind --callgrind-out-file=/dev/null "$binary" "$1" --size "$2" --no-trace 2>&1)
    local refs work
    refs=$(echo "$out" | sed -n 's/.*refs: *\([0-9,]*\).*/\1/p' | tr -d ,)
    work=$(echo "$out" | awk -v p="$1" '$1 == p { print $2 }')
    echo "$refs $work"
}

printf '%-11s %12s %16s\n' program work instructions/op
for program in "${programs[@]}"; do
    n=${size[$program]}
    read -r small work_small < <(run "$program" "$n")
    read -r large work_large < <(run "$program" $((2 * n)))
    # Each run is the program at its size plus at a tenth of it.
    per_op=$(python3 -c "print(round(($large - $small) / (1.1 * ($work_large - $work_small))))")
    printf '%-11s %12s %16s\n' "$program" "$work_small" "$per_op"
done
