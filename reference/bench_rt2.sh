#!/usr/bin/env bash
# Benchmark: CGAL Regular_triangulation_2 vs powerpack on identical input files.
#
#   reference/bench_rt2.sh [POWERPACK_BIN]
#
# For N in BENCH_SIZES (default 1e4 1e5 1e6) and the modes in BENCH_MODES
# (default: weighted = uniform points, w = (0.45 h u)^2 with h the point spacing,
# about 1% hidden; zero = uniform points, zero weights; grid = integer grid
# round(sqrt N)^2, equal weights) it writes the input to a temporary directory and runs
#   reference/build/rt2 IN -o /dev/null --time          (build time = range insert only)
#   POWERPACK_BIN triangulate --input IN --output /dev/null --stats
#                                                        (build time = its `build_seconds` line)
# Peak RSS is the whole process (input parsing included), from /usr/bin/time -v
# when available, else from the harness's own VmHWM report (powerpack's then n/a).
# Each run is repeated BENCH_REPEAT times (default 1) and the fastest build is kept.
# Without POWERPACK_BIN only the CGAL columns are filled. Prints a markdown table.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
bin="${1:-}"
if [[ -n "$bin" ]]; then
  if [[ "$bin" == */* ]]; then
    [[ -x "$bin" ]] || { echo "bench_rt2: $bin is not executable" >&2; exit 2; }
    bin="$(cd "$(dirname "$bin")" && pwd)/$(basename "$bin")"
  else
    command -v "$bin" >/dev/null 2>&1 || { echo "bench_rt2: $bin not found" >&2; exit 2; }
  fi
fi
sizes="${BENCH_SIZES:-10000 100000 1000000}"
modes="${BENCH_MODES:-weighted zero grid}"
repeat="${BENCH_REPEAT:-1}"
"$here/build.sh"
rt2="$here/build/rt2"
tmp="$(mktemp -d "${TMPDIR:-/tmp}/bench_rt2.XXXXXX")"
trap 'rm -rf "$tmp"' EXIT
have_time=0
[[ -x /usr/bin/time ]] && /usr/bin/time -v true >/dev/null 2>&1 && have_time=1

field() { awk -v k="$1" '$1 == k { print $2; exit }' "$2"; }
rss_of() {  # $1 = stderr file; prints MiB or n/a
  local kb
  kb="$(sed -n 's/^[[:space:]]*Maximum resident set size (kbytes): //p' "$1" | tail -n 1)"
  [[ -z "$kb" ]] && kb="$(field peak_rss_kb "$1")"
  if [[ -n "$kb" && "$kb" != -1 ]]; then awk -v k="$kb" 'BEGIN { printf "%.1f", k / 1024 }'; else echo n/a; fi
}
run_timed() {  # $1 = stderr file, rest = command
  local err="$1"; shift
  if [[ $have_time == 1 ]]; then /usr/bin/time -v "$@" 2>"$err"; else "$@" 2>"$err"; fi
}
min() { awk -v a="$1" -v b="$2" 'BEGIN { if (a == "") print b; else if (b == "") print a; else print (b + 0 < a + 0 ? b : a) }'; }

echo "| mode | N | hidden (CGAL) | CGAL build s | CGAL peak RSS MiB | powerpack build s | powerpack peak RSS MiB | powerpack / CGAL |"
echo "|---|---:|---:|---:|---:|---:|---:|---:|"
for n in $sizes; do
  for mode in $modes; do
    in="$tmp/$mode-$n.pts"
    python3 "$here/gen_rt2_cases.py" --bench "$mode" "$n" --out "$in"
    npts="$(grep -vc '^#' "$in")"
    c_best=""; c_rss=n/a; hidden=n/a
    for ((r = 0; r < repeat; r++)); do
      run_timed "$tmp/c.err" "$rt2" "$in" -o "$tmp/c.tri" --time || { echo "bench_rt2: rt2 failed on $in" >&2; cat "$tmp/c.err" >&2; exit 1; }
      c_best="$(min "$c_best" "$(field cgal_build_seconds "$tmp/c.err")")"
      c_rss="$(rss_of "$tmp/c.err")"
    done
    hidden="$(field hidden "$tmp/c.tri")"
    rm -f "$tmp/c.tri"
    o_best=""; o_rss=n/a; ratio=n/a
    if [[ -n "$bin" ]]; then
      for ((r = 0; r < repeat; r++)); do
        if run_timed "$tmp/o.err" "$bin" triangulate --input "$in" --output /dev/null --stats; then
          o_best="$(min "$o_best" "$(field build_seconds "$tmp/o.err")")"
          [[ $have_time == 1 ]] && o_rss="$(rss_of "$tmp/o.err")"
        else
          echo "bench_rt2: powerpack failed on $mode N=$npts: $(tail -n 3 "$tmp/o.err" | tr '\n' ' ')" >&2
          o_best="failed"; break
        fi
      done
      if [[ -n "$o_best" && "$o_best" != failed ]]; then
        ratio="$(awk -v o="$o_best" -v c="$c_best" 'BEGIN { if (c > 0) printf "%.2f", o / c; else print "n/a" }')"
      fi
    fi
    printf '| %s | %s | %s | %s | %s | %s | %s | %s |\n' "$mode" "$npts" "$hidden" "$c_best" "$c_rss" \
      "${o_best:-n/a}" "$o_rss" "$ratio"
    rm -f "$in"
  done
done
