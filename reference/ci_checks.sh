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
# The weighted skeleton needs CGAL 6, fetched from Debian's archive on first use
# (reference/build_ss2w.sh). A check that cannot run fails CI: there is no skip.
# SS2W_CASES (default 2000) random cases with a fresh seed (about 30 s).
rc=0
reference/live_check_ss2w.sh target/release/powerpack "$seed" "${SS2W_CASES:-2000}" || rc=$?
if [[ $rc -eq 3 ]]; then
  echo "live_check_ss2w: FAILED: CGAL 6 could not be fetched (reference/build_ss2w.sh), so the weighted skeleton was not checked" >&2
  exit 1
elif [[ $rc -ne 0 ]]; then
  exit "$rc"
fi
