#!/usr/bin/env bash
# Live cross-checks against CGAL, run by .ci/run: builds the harness and our binary, then
# compares both on freshly generated inputs (a new seed every run).
set -euo pipefail
cd "$(dirname "$0")/.."
reference/build.sh
cargo build --release --quiet
seed=${POWERPACK_LIVE_SEED:-$(date +%s)}
echo "live check seed $seed"
reference/live_check_rt2.sh target/release/powerpack "$seed"
reference/live_check_restricted.sh target/release/powerpack "$seed"
