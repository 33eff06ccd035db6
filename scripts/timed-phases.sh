#!/usr/bin/env bash
# `make test`'s phases, one after the other, each timed: a line as each ends, a table at the end (also when one
# fails, which is then the last row). docs/PERFORMANCE.md keeps the tables of a fresh machine and of CI.
# Use: scripts/timed-phases.sh NAME=TARGETS...   e.g. fmt=fmt-check "e2e=api-release e2e"
set -uo pipefail

MAKE=${MAKE:-make}
names=()
seconds=()
outcome=passed

minutes() { printf '%d min %02d s' $(($1 / 60)) $(($1 % 60)); }

table() {
    local total=0 i
    echo
    echo "make test, wall time per phase:"
    printf '  %-8s %s\n' phase time
    for i in "${!names[@]}"; do
        printf '  %-8s %s\n' "${names[$i]}" "$(minutes "${seconds[$i]}")"
        total=$((total + seconds[i]))
    done
    printf '  %-8s %s (%s)\n' total "$(minutes "$total")" "$outcome"
}

for phase in "$@"; do
    name=${phase%%=*}
    read -r -a targets <<<"${phase#*=}"
    start=$(date +%s)
    "$MAKE" --no-print-directory "${targets[@]}"
    status=$?
    names+=("$name")
    seconds+=($(($(date +%s) - start)))
    if [ "$status" -ne 0 ]; then
        outcome="phase $name failed"
        table
        exit "$status"
    fi
    echo "make test: phase $name done in $(minutes "${seconds[-1]}")"
done
table
