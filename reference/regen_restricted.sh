#!/usr/bin/env bash
# Regenerates the restricted-power-diagram reference data:
#   1. builds reference/build/restricted (if out of date),
#   2. rewrites the deterministic inputs reference/restricted/cases/*.pts
#      (+ reference/restricted/manifest.tsv) with gen_restricted_cases.py,
#   3. runs the CGAL harness on every case -> reference/restricted/expected/<case>.areas
#      (the shape is the file-name prefix before "__", else a "# shape: NAME" line;
#      its JSON is assets/shapes/NAME.json),
#   4. writes reference/restricted/expected/SUMMARY.tsv and fails if, for any case,
#      the exact cell areas do not sum exactly to the exact domain area.
# Usage: reference/regen_restricted.sh [--no-gen]   (--no-gen: keep the cases as they are)
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
shapes="$here/../assets/shapes"
"$here/build_restricted.sh"
bin="$here/build/restricted"
cases="$here/restricted/cases"
expected="$here/restricted/expected"

if [[ "${1:-}" != "--no-gen" ]]; then
  python3 "$here/gen_restricted_cases.py" --out "$cases" >/dev/null
fi
mkdir -p "$expected"

tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
shape_of() {
  local name="$1" pts="$2"
  if [[ "$name" == *__* ]]; then
    echo "${name%%__*}"
  else
    sed -n 's/^# *shape: *\([A-Za-z0-9_-]*\).*/\1/p' "$pts" | head -n 1
  fi
}

declare -A keep=()
names=()
for pts in "$cases"/*.pts; do
  name="$(basename "$pts" .pts)"
  shape="$(shape_of "$name" "$pts")"
  if [[ -z "$shape" || ! -f "$shapes/$shape.json" ]]; then
    echo "regen_restricted: $name: no shape (prefix SHAPE__ or '# shape: SHAPE')" >&2
    exit 1
  fi
  keep["$name.areas"]=1
  names+=("$name")
  echo "$pts $shapes/$shape.json $expected/$name.areas $tmp/$name.stats"
done >"$tmp/jobs"
mapfile -t jobs <"$tmp/jobs"

# Two at a time (the harness is single-threaded).
run_one() {
  local pts="$1" shape="$2" out="$3" stats="$4"
  if ! "$bin" "$shape" "$pts" -o "$out" --stats 2>"$stats"; then
    echo "regen_restricted: harness failed on $(basename "$pts" .pts):" >&2
    cat "$stats" >&2
    return 1
  fi
}
export -f run_one
export bin
bad=0
printf '%s\n' "${jobs[@]}" | xargs -P "${JOBS:-2}" -L 1 bash -c 'run_one "$@"' _ || bad=1

summary="$expected/SUMMARY.tsv"
{
  printf '# name\tn_input\tdimension\tvertices\thidden\tcells_in_domain\tpartition_exact\tseconds\n'
  for pts in "$cases"/*.pts; do
    name="$(basename "$pts" .pts)"
    s="$tmp/$name.stats"
    get() { awk -v k="$1" '$1 == k { print $2 }' "$2"; }
    [[ -f "$s" ]] || continue
    pe="$(get partition_exact "$s")"
    if [[ "$pe" != 1 ]]; then
      echo "regen_restricted: $name: exact areas do not sum to the domain area" >&2
      bad=1
    fi
    printf '%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\n' "$name" "$(get n_input "$expected/$name.areas")" \
      "$(get dimension "$s")" "$(get vertices "$s")" "$(get hidden "$s")" \
      "$(get cells_in_domain "$s")" "$pe" "$(get seconds "$s")"
  done
} >"$tmp/summary"
# The timing column changes from run to run; keep it out of the committed summary.
cut -f1-7 "$tmp/summary" >"$summary"
# Drop expected outputs of cases that no longer exist.
for f in "$expected"/*.areas; do
  [[ -e "$f" ]] || continue
  [[ -n "${keep[$(basename "$f")]:-}" ]] || rm -f "$f"
done
total="$(awk -F'\t' '!/^#/ { s += $8 } END { printf "%.1f", s }' "$tmp/summary")"
echo "regen_restricted: ${#names[@]} cases -> $expected (harness time ${total} s; summary: $summary)"
exit "$bad"
