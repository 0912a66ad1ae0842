#!/usr/bin/env bash
# DEM stability check in CI (issue #8): settles packings in LIGGGHTS and asserts that
# ours is STABLE, that ours inflated by 15 % EXPLODES, that the SPH baseline's packing
# before its overlap fix is not STABLE and that the Poisson baseline's (which never
# overlaps) is; and, in periodic mode (issue #22: a periodic box, no gravity), that a
# periodic packing is STABLE and the same packing inflated by 2 % is not.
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

# Baselines write their packing before the overlap fix to particles_unfixed.csv. Both
# must run and write it: a baseline that fails, or writes no such file, fails the check.
# SPH before its fix must not be STABLE (README: it EXPLODES); the fair Poisson baseline
# never overlaps, so before its "fix" it must be STABLE.
for method in sph poisson; do
  if ! "$POWERPACK" sample bunny --method "$method" --out "$work/$method" --quiet \
      >/dev/null 2>"$work/$method.err"; then
    echo "FAIL: sample bunny --method $method failed: $(head -c 400 "$work/$method.err")"
    exit 1
  fi
  if [ ! -f "$work/$method/particles_unfixed.csv" ]; then
    echo "FAIL: sample bunny --method $method wrote no particles_unfixed.csv"
    exit 1
  fi
  echo "== dem: $method before its overlap fix"
  "$POWERPACK" dem-check "$work/$method" --unfixed
  v=$(verdict "$work/$method/dem_unfixed.json")
  case "$method:$v" in
    sph:STORED_ENERGY | sph:EXPLODES | poisson:STABLE) ;;
    sph:*) echo "FAIL: the unfixed SPH packing is ${v:-without a verdict}, expected STORED_ENERGY or EXPLODES"; exit 1 ;;
    poisson:*) echo "FAIL: the unfixed Poisson packing is ${v:-without a verdict}, expected STABLE (it never overlaps)"; exit 1 ;;
  esac
done
echo "== dem: a periodic cell (no gravity, boundary p p p)"
"$POWERPACK" sample --periodic 3000,3000 --out "$work/periodic" --quiet >/dev/null
grep -q '"width": 3000' "$work/periodic/summary.json"
"$POWERPACK" dem-check "$work/periodic"
v=$(verdict "$work/periodic/dem.json")
[ "$v" = STABLE ] || { echo "FAIL: the periodic packing is $v, expected STABLE"; exit 1; }
"$POWERPACK" dem-check "$work/periodic" --inflate 1.02 --steps 4000
v=$(verdict "$work/periodic/dem_inflated.json")
[ "$v" != STABLE ] || { echo "FAIL: the periodic packing inflated by 2% is STABLE"; exit 1; }
echo "DEM OK"
