#!/usr/bin/env bash
# Live differential check of powerpack's restricted power diagram against CGAL.
#
#   reference/live_check_restricted.sh POWERPACK_BIN [SEED]
#
# Generates a fresh batch of 10 cases (gen_restricted_cases.py --random SEED; SEED
# defaults to the current time): random shapes, sizes and families, among them the
# exact-tie placements where the diagram clips instead of stitching. On each it runs
#   reference/build/restricted SHAPE.json CASE -o cgal.areas --stats
#   POWERPACK_BIN cells SHAPE --sites CASE --csv ours.csv
# and compares every site's cell area: they must agree within 1e-9 of the domain area
# (CGAL's are exact, rounded once; ours are float constructions), and CGAL's exact
# areas must sum exactly to the domain's. Prints one line per case and a summary; exit 0
# if everything agrees, 1 on any difference or powerpack failure, 2 on a setup error.
# The temporary directory is kept (and printed) when something fails.
set -uo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"

if [[ $# -lt 1 || $# -gt 2 || "$1" == "-h" || "$1" == "--help" ]]; then
  echo "usage: $0 POWERPACK_BIN [SEED]" >&2
  exit 2
fi
bin="$1"
seed="${2:-$(date +%s)}"
if [[ ! "$seed" =~ ^[0-9]+$ ]]; then
  echo "live_check_restricted: SEED must be a non-negative integer, got '$seed'" >&2
  exit 2
fi
[[ -x "$bin" && ! -d "$bin" ]] || { echo "live_check_restricted: $bin is not an executable file" >&2; exit 2; }
command -v python3 >/dev/null 2>&1 || { echo "live_check_restricted: python3 not found" >&2; exit 2; }
"$here/build_restricted.sh" || { echo "live_check_restricted: building the CGAL harness failed" >&2; exit 2; }
harness="$here/build/restricted"
shapes="$here/../assets/shapes"
tmp="$(mktemp -d "${TMPDIR:-/tmp}/live_check_restricted.XXXXXX")"
python3 "$here/gen_restricted_cases.py" --random "$seed" --out "$tmp/cases" >/dev/null ||
  { echo "live_check_restricted: case generation failed" >&2; rm -rf "$tmp"; exit 2; }

pass=0
fail=0
for pts in "$tmp"/cases/*.pts; do
  name="$(basename "$pts" .pts)"
  shape="${name%%__*}"
  if ! "$harness" "$shapes/$shape.json" "$pts" -o "$tmp/$name.cgal" --stats >"$tmp/$name.stats" 2>&1; then
    echo "FAIL  $name: the CGAL harness failed"; fail=$((fail + 1)); continue
  fi
  if ! grep -q "^partition_exact 1" "$tmp/$name.stats"; then
    echo "FAIL  $name: CGAL's exact areas do not sum to the domain area"; fail=$((fail + 1)); continue
  fi
  if ! "$bin" cells "$shape" --sites "$pts" --csv "$tmp/$name.csv" 2>"$tmp/$name.log"; then
    echo "FAIL  $name: powerpack cells failed: $(tail -n 1 "$tmp/$name.log")"; fail=$((fail + 1)); continue
  fi
  if line="$(python3 - "$tmp/$name.cgal" "$tmp/$name.csv" <<'PY'
import sys
cgal, ours = {}, {}
domain = None
for line in open(sys.argv[1]):
    k, v = line.split()[:2]
    if k == "domain_area":
        domain = float(v)
    elif k != "n_input":
        cgal[int(k)] = float(v)
for line in list(open(sys.argv[2]))[1:]:
    f = line.strip().split(",")
    ours[int(f[0])] = float(f[1])
if set(cgal) != set(ours):
    print(f"site sets differ ({len(cgal)} vs {len(ours)})")
    sys.exit(1)
worst = max(abs(cgal[i] - ours[i]) for i in cgal) / domain
bad = [i for i in cgal if abs(cgal[i] - ours[i]) > 1e-9 * domain]
print(f"{len(cgal)} sites, worst area difference {worst:.1e} of the domain area"
      + (f"; {len(bad)} beyond 1e-9, first site {bad[0]}" if bad else ""))
sys.exit(1 if bad else 0)
PY
)"; then
    echo "ok    $name: $line ($(sed -n 's/.* cells, //p' "$tmp/$name.log"))"
    pass=$((pass + 1))
  else
    echo "FAIL  $name: $line"; fail=$((fail + 1))
  fi
done
echo "live_check_restricted: seed $seed: $pass/$((pass + fail)) cases agree, $fail failed"
if [[ $fail -gt 0 ]]; then
  echo "live_check_restricted: inputs and outputs kept in $tmp" >&2
  exit 1
fi
rm -rf "$tmp"
