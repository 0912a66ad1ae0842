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
#
#   reference/bench_rt2.sh --whole POWERPACK_BIN
#
# Whole-process mode: both processes read the same input file and write the same text
# format to a file (not /dev/null):
#   reference/build/rt2 IN -o C.tri
#   POWERPACK_BIN triangulate --input IN --output O.tri --stats     (self-check on)
# run as BENCH_REPEAT (default 5) alternating pairs, CGAL first in odd pairs and ours
# first in even ones. Wall time is the whole process (date +%s%N around it); each
# pair gives a ratio ours / CGAL, and the table shows the median ratio, the median wall
# of each, our median parse / build / check / write seconds (from --stats), the peak
# RSS of each (largest over the runs, /usr/bin/time -v) in bytes per input point, and
# whether the two outputs are the same bytes (they need not be where the
# triangulation is not unique, e.g. the grid). `uptime` is printed before and after.
# BENCH_EXTRA adds arguments to our command (e.g. BENCH_EXTRA=--no-check).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
whole=0
if [[ "${1:-}" == "--whole" ]]; then
  whole=1
  shift
  [[ -n "${1:-}" ]] || { echo "bench_rt2: --whole needs POWERPACK_BIN" >&2; exit 2; }
fi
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
if [[ $whole == 1 ]]; then repeat="${BENCH_REPEAT:-5}"; else repeat="${BENCH_REPEAT:-1}"; fi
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

if [[ $whole == 1 ]]; then
  now() { date +%s%N; }
  wall_of() {  # $1 = start ns, $2 = end ns
    awk -v a="$1" -v b="$2" 'BEGIN { printf "%.4f\n", (b - a) / 1e9 }'
  }
  median() { sort -g | awk '{ v[NR] = $1 } END { if (NR == 0) print "n/a"; else if (NR % 2) print v[(NR + 1) / 2]; else printf "%.4f\n", (v[NR / 2] + v[NR / 2 + 1]) / 2 }'; }
  kb_of() { sed -n 's/^[[:space:]]*Maximum resident set size (kbytes): //p' "$1" | tail -n 1; }
  read -r -a extra <<<"${BENCH_EXTRA:-}"
  run_c() {
    local t0 t1
    t0="$(now)"
    run_timed "$tmp/c.err" "$rt2" "$in" -o "$tmp/c.tri" \
      || { echo "bench_rt2: rt2 failed on $in" >&2; cat "$tmp/c.err" >&2; exit 1; }
    t1="$(now)"
    wall_of "$t0" "$t1" >>"$tmp/c.wall"
    [[ $have_time == 1 ]] && kb_of "$tmp/c.err" >>"$tmp/c.kb"
    return 0
  }
  run_o() {
    local t0 t1
    t0="$(now)"
    run_timed "$tmp/o.err" "$bin" triangulate --input "$in" --output "$tmp/o.tri" --stats "${extra[@]}" \
      || { echo "bench_rt2: powerpack failed on $in: $(tail -n 3 "$tmp/o.err" | tr '\n' ' ')" >&2; exit 1; }
    t1="$(now)"
    wall_of "$t0" "$t1" >>"$tmp/o.wall"
    [[ $have_time == 1 ]] && kb_of "$tmp/o.err" >>"$tmp/o.kb"
    for k in parse build validate write; do
      v="$(field "${k}_seconds" "$tmp/o.err")"
      [[ -n "$v" ]] && echo "$v" >>"$tmp/o.$k"
    done
    return 0
  }
  echo "load before: $(uptime)"
  echo
  echo "| mode | N | ours / CGAL wall (median of $repeat pairs) | CGAL wall s | ours wall s | parse s | build s | check s | write s | CGAL peak B/pt | ours peak B/pt | same bytes |"
  echo "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|"
  for n in $sizes; do
    for mode in $modes; do
      in="$tmp/$mode-$n.pts"
      python3 "$here/gen_rt2_cases.py" --bench "$mode" "$n" --out "$in"
      npts="$(grep -vc '^#' "$in")"
      rm -f "$tmp"/c.wall "$tmp"/o.wall "$tmp"/c.kb "$tmp"/o.kb "$tmp"/o.parse "$tmp"/o.build \
        "$tmp"/o.validate "$tmp"/o.write "$tmp"/ratios
      for ((r = 0; r < repeat; r++)); do
        if ((r % 2 == 0)); then run_c; run_o; else run_o; run_c; fi
        paste <(tail -n 1 "$tmp/o.wall") <(tail -n 1 "$tmp/c.wall") \
          | awk '{ printf "%.4f\n", $1 / $2 }' >>"$tmp/ratios"
      done
      same=no
      cmp -s "$tmp/c.tri" "$tmp/o.tri" && same=yes
      bpp() {  # $1 = kb file
        if [[ -s "$1" ]]; then
          sort -g "$1" | tail -n 1 | awk -v n="$npts" '{ printf "%.0f", $1 * 1024 / n }'
        else echo n/a; fi
      }
      med() { if [[ -s "$1" ]]; then median <"$1"; else echo n/a; fi; }
      printf '| %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s |\n' "$mode" "$npts" \
        "$(median <"$tmp/ratios")" "$(med "$tmp/c.wall")" "$(med "$tmp/o.wall")" \
        "$(med "$tmp/o.parse")" "$(med "$tmp/o.build")" "$(med "$tmp/o.validate")" \
        "$(med "$tmp/o.write")" "$(bpp "$tmp/c.kb")" "$(bpp "$tmp/o.kb")" "$same"
      rm -f "$in" "$tmp/c.tri" "$tmp/o.tri"
    done
  done
  echo
  echo "load after: $(uptime)"
  exit 0
fi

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
