#!/usr/bin/env bash
# Regenerates the rt2 reference data:
#   1. builds reference/build/rt2 (if out of date),
#   2. rewrites the deterministic inputs reference/rt2/cases/*.pts (+ manifest.tsv),
#   3. runs the CGAL harness on every case -> reference/rt2/expected/<name>.tri,
#   4. writes reference/rt2/expected/SUMMARY.tsv (counts + exact degeneracy census)
#      and fails if a gp_* case is not in general position, or if a non-borderline
#      case has a borderline site (a zero-area power cell).
# Usage: reference/regen_rt2.sh
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
"$here/build.sh"
rt2="$here/build/rt2"
cases="$here/rt2/cases"
expected="$here/rt2/expected"

python3 "$here/gen_rt2_cases.py" --out "$cases" >/dev/null
# (--out given explicitly, so the manifest goes next to the cases; keep the
#  canonical copy one level up, as gen_rt2_cases.py does without --out.)
mv -f "$cases/manifest.tsv" "$here/rt2/manifest.tsv"
mkdir -p "$expected"

summary="$expected/SUMMARY.tsv"
tmp_summary="$(mktemp)"
trap 'rm -f "$tmp_summary" "$tmp_summary.err"' EXIT
printf '# name\tn_input\tdimension\tvertices\thidden\tfaces\tflat_edges\tborderline_vertices\tborderline_hidden\tgeneral_position\n' >"$tmp_summary"
bad=0
count=0
declare -A keep=()
for pts in "$cases"/*.pts; do
  name="$(basename "$pts" .pts)"
  keep["$name.tri"]=1
  out="$expected/$name.tri"
  if ! "$rt2" "$pts" -o "$out" --degeneracy --validate 2>"$tmp_summary.err"; then
    echo "regen: rt2 failed on $name:" >&2
    cat "$tmp_summary.err" >&2
    bad=1
    continue
  fi
  get() { awk -v k="$1" '$1 == k { print $2 }' "$2"; }
  e="$tmp_summary.err"
  gp="$(get general_position "$e")"
  bv="$(get borderline_vertices "$e")"
  bh="$(get borderline_hidden "$e")"
  printf '%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\n' "$name" \
    "$(get n_input "$out")" "$(get dimension "$out")" "$(get vertices "$out")" \
    "$(get hidden "$out")" "$(get faces "$out")" "$(get flat_edges "$e")" "$bv" "$bh" "$gp" \
    >>"$tmp_summary"
  case "$name" in
    gp_*) if [[ "$gp" != 1 ]]; then echo "regen: $name is named gp_ but is not in general position" >&2; bad=1; fi ;;
    borderline_*) if [[ "$bv" == 0 && "$bh" == 0 ]]; then echo "regen: $name has no borderline site" >&2; bad=1; fi ;;
    *) if [[ "$bv" != 0 || "$bh" != 0 ]]; then echo "regen: $name has borderline sites (rename it borderline_*)" >&2; bad=1; fi ;;
  esac
  count=$((count + 1))
done
# Drop expected outputs of cases that no longer exist.
for tri in "$expected"/*.tri; do
  [[ -e "$tri" ]] || continue
  [[ -n "${keep[$(basename "$tri")]:-}" ]] || rm -f "$tri"
done
mv -f "$tmp_summary" "$summary"
echo "regen: $count cases -> $expected (summary: $summary)"
exit "$bad"
