#!/usr/bin/env bash
# Measures the DEM table of docs/dem.md: for each shape, our packing, the same packing
# with radii inflated by 2% and 15%, and (when the baselines exist) the SPH and Poisson
# packings before their overlap fix. Prints a Markdown table and writes
# OUT_DIR/dem_energy.svg (docs/dem_energy.svg); needs liggghts and jq.
# Usage: scripts/dem_check_table.sh [OUT_DIR] [SHAPE...]   (default: bunny cow teapot)
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-powerpack-out/dem}
shift || true
shapes=("$@")
[ ${#shapes[@]} -gt 0 ] || shapes=(bunny cow teapot)
bin=${POWERPACK:-target/release/powerpack}
[ -x "$bin" ] || cargo build --release --quiet
# A binary with `sample --method sph|poisson`, if not this one (before the merge).
baselines=${BASELINES_BIN:-$bin}

row() { # shape, packing label, dem json, sample seconds
  jq -r --arg s "$1" --arg p "$2" '.report |
    "| \($s) | \($p) | \(.particles) | **\(.verdict)** | \(.released | . * 10 | round / 10) | \(.released_rel | . * 1000 | round / 1000) | \(.early_ke_ratio | . * 100 | round / 100) | \(.max_speed | . * 100 | round / 100) | \(.thrown_out) | \(.liggghts_seconds | . * 10 | round / 10) |"' "$3"
}

echo "| shape | packing | discs | verdict | released energy (J/m) | released / E_ref | early KE / free fall | max speed (m/s) | thrown out | LIGGGHTS (s) |"
echo "|---|---|---:|---|---:|---:|---:|---:|---:|---:|"
for s in "${shapes[@]}"; do
  d="$out/$s"
  "$bin" sample "$s" --out "$d" --quiet >/dev/null
  "$bin" dem-check "$d" >/dev/null
  row "$s" "ours" "$d/dem.json"
  for f in 1.02 1.15; do
    "$bin" dem-check "$d" --inflate "$f" >/dev/null
    cp "$d/dem_inflated.json" "$d/dem_inflated_$f.json"
    row "$s" "ours, radii x $f" "$d/dem_inflated_$f.json"
  done
  for m in sph poisson; do
    if "$baselines" sample "$s" --method "$m" --out "$out/$s-$m" --quiet >/dev/null 2>&1 &&
      [ -f "$out/$s-$m/particles_unfixed.csv" ]; then
      "$bin" dem-check "$out/$s-$m" --unfixed >/dev/null
      row "$s" "$m, before overlap fix" "$out/$s-$m/dem_unfixed.json"
      "$bin" dem-check "$out/$s-$m" >/dev/null
      row "$s" "$m, after overlap fix" "$out/$s-$m/dem.json"
    fi
  done
done

# The energy picture of docs/dem_energy.svg (like the paper's Fig. 10): the first shape,
# ours against the SPH baseline before and after its fix (when present) and ours x 1.02.
s=${shapes[0]}
d="$out/$s"
cmp=()
[ -f "$out/$s-sph/dem_unfixed.json" ] && cmp+=(--compare "$out/$s-sph/dem_unfixed.json" --compare "$out/$s-sph/dem.json")
cmp+=(--compare "$d/dem_inflated_1.02.json")
"$bin" dem-check "$d" "${cmp[@]}" >/dev/null
sed -e "s|$out/$s-sph/particles_unfixed.csv|$s, SPH baseline before its overlap fix|g" \
  -e "s|$out/$s-sph/particles.csv|$s, SPH baseline after its overlap fix|g" \
  -e "s|$d/particles.csv radii x \([0-9.]*\)|$s, ours with radii x \1 (overlapping)|g" \
  -e "s|$d/particles.csv|$s, ours|g" "$d/dem_energy.svg" >"$out/dem_energy.svg"
echo >&2 "energy picture: $out/dem_energy.svg"
