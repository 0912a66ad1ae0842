#!/usr/bin/env bash
# CI sample of the stress suite: 2000 cases (STRESS_CASES) with a fresh seed each run
# (STRESS_SEED to replay one), then a build of the cargo-fuzz targets when a nightly
# toolchain and cargo-fuzz are installed (the proptest equivalent,
# tests/fuzz_regressions.rs, runs with `cargo test` either way).
# Exits non-zero if any stress case is invalid or panics, or the fuzz build fails.
set -euo pipefail
cd "$(dirname "$0")/.."

cases="${STRESS_CASES:-2000}"
seed="${STRESS_SEED:-$(od -An -N8 -tu8 /dev/urandom | tr -d ' ')}"
echo "stress: $cases cases, seed $seed (replay: STRESS_SEED=$seed $0)"
cargo build --release --quiet
./target/release/powerpack stress --cases "$cases" --seed "$seed" --quiet

if [ "${STRESS_SKIP_FUZZ_BUILD:-0}" = 1 ]; then
    echo "fuzz: build skipped (STRESS_SKIP_FUZZ_BUILD=1)"
elif cargo +nightly fuzz --version >/dev/null 2>&1; then
    echo "fuzz: building the cargo-fuzz targets"
    (cd fuzz && cargo +nightly fuzz build -s none -O)
else
    echo "fuzz: nightly or cargo-fuzz not available; tests/fuzz_regressions.rs covers the targets"
fi
