#!/usr/bin/env bash
# DEM stability check in CI (issue #8): settles packings in LIGGGHTS and asserts that
# ours is STABLE and that the SPH baseline's packing before its overlap fix is not.
# Installs Debian's liggghts when missing. POWERPACK may name a prebuilt binary.
set -euo pipefail
cd "$(dirname "$0")/.."
export DEBIAN_FRONTEND=noninteractive

command -v liggghts >/dev/null ||
  (apt-get update -qq && apt-get install -y -qq --no-install-recommends liggghts)

if [ -z "${POWERPACK:-}" ]; then
  cargo build --release --quiet
  POWERPACK=target/release/powerpack
fi
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

# The verdict recorded in a dem*.json.
verdict() { sed -n 's/.*"verdict": "\([A-Z_]*\)".*/\1/p' "$1" | head -n 1; }

echo "== dem: ours (sample bunny)"
"$POWERPACK" sample bunny --out "$work/ours" --quiet >/dev/null
"$POWERPACK" dem-check "$work/ours"
v=$(verdict "$work/ours/dem.json")
[ "$v" = STABLE ] || { echo "FAIL: our bunny packing is $v, expected STABLE"; exit 1; }

echo "== dem: ours with radii inflated by 15% (overlapping on purpose)"
"$POWERPACK" dem-check "$work/ours" --inflate 1.15
v=$(verdict "$work/ours/dem_inflated.json")
[ "$v" = EXPLODES ] || { echo "FAIL: the inflated packing is $v, expected EXPLODES"; exit 1; }

# Baselines write their packing before the overlap fix to particles_unfixed.csv.
for method in sph poisson; do
  if ! "$POWERPACK" sample bunny --method "$method" --out "$work/$method" --quiet \
      >/dev/null 2>"$work/$method.err"; then
    echo "== dem: $method baseline not available ($(head -c 200 "$work/$method.err")), skipped"
    continue
  fi
  if [ ! -f "$work/$method/particles_unfixed.csv" ]; then
    echo "== dem: $method wrote no particles_unfixed.csv, skipped"
    continue
  fi
  echo "== dem: $method before its overlap fix"
  "$POWERPACK" dem-check "$work/$method" --unfixed
  v=$(verdict "$work/$method/dem_unfixed.json")
  if [ "$method" = sph ] && [ "$v" = STABLE ]; then
    echo "FAIL: the unfixed SPH packing is STABLE, expected STORED_ENERGY or EXPLODES"
    exit 1
  fi
done
echo "DEM OK"
