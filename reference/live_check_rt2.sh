#!/usr/bin/env bash
# Live differential check of powerpack's regular triangulation against CGAL.
#
#   reference/live_check_rt2.sh POWERPACK_BIN [SEED]
#
# Generates a fresh batch of ~13 cases (gen_rt2_cases.py --random SEED; SEED
# defaults to the current time) into a temporary directory, runs
#   reference/build/rt2 CASE -o cgal.tri --degeneracy
#   POWERPACK_BIN triangulate --input CASE --output ours.tri
# on each and compares them with compare_tri.py:
#   * n_input, dimension, vertices and hidden must be identical, always;
#   * faces must be identical for gp_* cases (general position; the harness
#     re-certifies this exactly, a gp_ case that is not is compared as degenerate);
#   * for the other (degenerate) cases the face count must agree and powerpack's
#     faces are validated exactly (CCW, tiling of the hull, local regularity).
# Prints one line per case and a summary; exit 0 if everything agrees, 1 on any
# difference or powerpack failure, 2 on a setup error. The temporary directory
# is kept (and printed) when something fails.
# Environment: LIVE_TIMEOUT (seconds per powerpack run, default 300).
set -uo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"

if [[ $# -lt 1 || $# -gt 2 || "$1" == "-h" || "$1" == "--help" ]]; then
  echo "usage: $0 POWERPACK_BIN [SEED]" >&2
  exit 2
fi
bin="$1"
seed="${2:-$(date +%s)}"
if [[ ! "$seed" =~ ^[0-9]+$ ]]; then
  echo "live_check_rt2: SEED must be a non-negative integer, got '$seed'" >&2
  exit 2
fi
# Resolve the binary: a path (made absolute) or a command on PATH.
if [[ "$bin" == */* ]]; then
  [[ -x "$bin" && ! -d "$bin" ]] || { echo "live_check_rt2: $bin is not an executable file" >&2; exit 2; }
  bin="$(cd "$(dirname "$bin")" && pwd)/$(basename "$bin")"
else
  command -v "$bin" >/dev/null 2>&1 || { echo "live_check_rt2: $bin not found on PATH" >&2; exit 2; }
fi
command -v python3 >/dev/null 2>&1 || { echo "live_check_rt2: python3 not found" >&2; exit 2; }

"$here/build.sh" || { echo "live_check_rt2: building the CGAL harness failed" >&2; exit 2; }
rt2="$here/build/rt2"
timeout_s="${LIVE_TIMEOUT:-300}"
tmp="$(mktemp -d "${TMPDIR:-/tmp}/live_check_rt2.XXXXXX")"
python3 "$here/gen_rt2_cases.py" --random "$seed" --out "$tmp/cases" >/dev/null ||
  { echo "live_check_rt2: case generation failed" >&2; rm -rf "$tmp"; exit 2; }

pass=0
fail=0
total=0
exact=0
failed_names=()
for pts in "$tmp/cases"/*.pts; do
  name="$(basename "$pts" .pts)"
  n="$(awk -F'\t' -v k="$name" '$1 == k { print $2 }' "$tmp/cases/manifest.tsv")"
  dir="$tmp/out/$name"
  mkdir -p "$dir"
  total=$((total + 1))
  if ! "$rt2" "$pts" -o "$dir/cgal.tri" --degeneracy 2>"$dir/cgal.err"; then
    echo "ERROR $name: CGAL harness failed: $(head -c 300 "$dir/cgal.err")"
    fail=$((fail + 1)); failed_names+=("$name"); continue
  fi
  mode=any
  note=""
  if [[ "$name" == gp_* ]]; then
    if [[ "$(awk '$1 == "general_position" { print $2 }' "$dir/cgal.err")" == 1 ]]; then
      mode=exact
      exact=$((exact + 1))
    else
      note=" (not certified general position: faces not compared)"
    fi
  fi
  if [[ "$(awk '$1 == "borderline_vertices" || $1 == "borderline_hidden" { s += $2 } END { print s + 0 }' "$dir/cgal.err")" != 0 ]]; then
    note="$note (has borderline sites: a hidden-set difference may be legitimate)"
  fi
  rc=0
  timeout "$timeout_s" "$bin" triangulate --input "$pts" --output "$dir/ours.tri" \
    >"$dir/ours.out" 2>"$dir/ours.err" || rc=$?
  if [[ $rc -ne 0 ]]; then
    why="exit status $rc"
    [[ $rc -eq 124 ]] && why="timed out after ${timeout_s}s"
    echo "FAIL  $name (n=$n): powerpack $why: $(tr '\n' ' ' <"$dir/ours.err" | head -c 300)"
    fail=$((fail + 1)); failed_names+=("$name"); continue
  fi
  if python3 "$here/compare_tri.py" "$dir/cgal.tri" "$dir/ours.tri" --faces "$mode" --pts "$pts" \
      >"$dir/diff.txt" 2>&1; then
    echo "ok    $name (n=$n, faces $mode)$note"
    pass=$((pass + 1))
  else
    echo "FAIL  $name (n=$n, faces $mode)$note:"
    sed 's/^/        /' "$dir/diff.txt" | head -n 12
    fail=$((fail + 1)); failed_names+=("$name")
  fi
done

echo "live_check_rt2: seed $seed: $pass/$total cases agree ($exact with exact face comparison), $fail failed"
if [[ $fail -ne 0 ]]; then
  echo "live_check_rt2: failed: ${failed_names[*]}"
  echo "live_check_rt2: inputs and outputs kept in $tmp (reproduce: $0 $1 $seed)"
  exit 1
fi
rm -rf "$tmp"
exit 0
