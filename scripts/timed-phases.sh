#!/usr/bin/env bash
# `make test`'s phases, one after the other, each timed: a line as each ends, a table at the end (also when one
# fails, which is then the last row). Wall time, and the processor time the phase's commands used (user + system,
# all cores): on a machine busy with other work the second still says what the phase costs. docs/PERFORMANCE.md
# keeps the tables of a fresh machine and of CI.
# Use: scripts/timed-phases.sh NAME=TARGETS...   e.g. fmt=fmt-check "e2e=api-release e2e"
set -uo pipefail

MAKE=${MAKE:-make}
names=()
seconds=()
cpu=()
outcome=passed

# The processor seconds this shell's finished children used so far, in $cpu_now (bash's `times`, second line:
# user, system). `times` must run in this very shell, not in a $(…) subshell whose children start at zero.
TIMES=$(mktemp)
trap 'rm -f "$TIMES"' EXIT
cpu_now=0
read_cpu() {
    local user system
    times >"$TIMES"
    read -r user system < <(tail -n 1 "$TIMES")
    cpu_now=$(awk -v u="$user" -v s="$system" 'function sec(t) { split(t, p, "m"); return p[1] * 60 + p[2] }
        BEGIN { printf "%d", sec(u) + sec(s) }')
}

minutes() { printf '%d min %02d s' $(($1 / 60)) $(($1 % 60)); }

table() {
    local total=0 total_cpu=0 i
    echo
    echo "make test, time per phase:"
    printf '  %-8s %-14s %s\n' phase wall processor
    for i in "${!names[@]}"; do
        printf '  %-8s %-14s %s\n' "${names[$i]}" "$(minutes "${seconds[$i]}")" "$(minutes "${cpu[$i]}")"
        total=$((total + seconds[i]))
        total_cpu=$((total_cpu + cpu[i]))
    done
    printf '  %-8s %-14s %s (%s)\n' total "$(minutes "$total")" "$(minutes "$total_cpu")" "$outcome"
}

for phase in "$@"; do
    name=${phase%%=*}
    read -r -a targets <<<"${phase#*=}"
    start=$(date +%s)
    read_cpu
    start_cpu=$cpu_now
    "$MAKE" --no-print-directory "${targets[@]}"
    status=$?
    names+=("$name")
    seconds+=($(($(date +%s) - start)))
    read_cpu
    cpu+=($((cpu_now - start_cpu)))
    if [ "$status" -ne 0 ]; then
        outcome="phase $name failed"
        table
        exit "$status"
    fi
    echo "make test: phase $name done in $(minutes "${seconds[-1]}") (processor $(minutes "${cpu[-1]}"))"
done
table
