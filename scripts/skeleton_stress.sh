#!/usr/bin/env bash
# Every straight-skeleton stress set of the README's table, one block of counts per run
# (about 9 minutes on one core): each TEST with its default (seed 12345, 20 000 trials)
# and with seeds 1..K at 100 000 trials. Every run asserts the outcome the README
# documents (StressTally::finish in tests/skeleton.rs: 0 invalid, 0 float decisions, no
# typed error but EnclosedByWalls on a weighted polygon); the script stops with a
# non-zero status at the first run that fails. .ci/run runs the default-seed sets.
set -euo pipefail
cd "$(dirname "$0")/.."
cargo test --release --test skeleton --no-run --quiet
run() { # TEST SEED (or "default")
    echo "== $1 seed $2"
    if [ "$2" = default ]; then
        cargo test --release --quiet --test skeleton "$1" -- --ignored --nocapture
    else
        STRESS_SEED=$2 STRESS_TRIALS=100000 \
            cargo test --release --quiet --test skeleton "$1" -- --ignored --nocapture
    fi | grep -v -E '^(running|test result|$)'
}
sets="stress_counts_integer_stars:10 stress_counts_nudged_stars:6 stress_counts_with_holes:5
stress_counts_nudged_with_holes:5 stress_counts_short_edges:5"
for s in $sets; do
    name=${s%%:*}
    run "$name" default
    for seed in $(seq 1 "${s##*:}"); do run "$name" "$seed"; done
done
