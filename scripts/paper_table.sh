#!/usr/bin/env bash
# `--method paper` on every embedded shape and seeds 1-3 (PAPER_SEEDS, PAPER_SHAPES to
# change them), 3000 iterations, stopped at the freeze; prints a markdown table of the
# seed means beside the paper's Table 1 and the authors' code (run with the same PSD,
# figures from issue 19), and one line per run.
#
# With --check it also asserts, on cow and bunny, what issue 19 asks of `paper` against
# the authors' code: mean porosity within 0.02, mean disc count within 20 %, and no
# overlap or escape (the exact check). Exits non-zero when any fails.
set -euo pipefail
cd "$(dirname "$0")/.."
check=0
[[ "${1:-}" == "--check" ]] && check=1
shapes="${PAPER_SHAPES:-bunny dragon horse woody teapot spot cow}"
seeds="${PAPER_SEEDS:-1 2 3}"
[[ $check == 1 ]] && shapes="${PAPER_SHAPES:-cow bunny}"
cargo build --release --quiet
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
for s in $shapes; do
  for seed in $seeds; do
    start=$EPOCHREALTIME
    ./target/release/powerpack sample "$s" --method paper --seed "$seed" --quiet \
      --out "$out/$s-$seed" >/dev/null
    python3 -c "print($EPOCHREALTIME - $start)" >"$out/$s-$seed/wall"
  done
done
python3 - "$out" "$check" "$shapes" "$seeds" <<'EOF'
import json, statistics, sys
out, check, shapes, seeds = sys.argv[1], sys.argv[2] == "1", sys.argv[3].split(), sys.argv[4].split()
# The paper's Table 1 (its own method) and the authors' code run here with eq. 10's
# masses, 3000 iterations (issue 19; cow: mean of seeds 1 and 2).
table1 = {"bunny": 0.124, "dragon": 0.18, "horse": 0.16, "woody": 0.161, "teapot": 0.164,
          "spot": 0.168, "cow": 0.17}
authors = {"cow": (0.1755, 441.5), "bunny": (0.160, 909)}
rows, failures = [], []
print("| shape | paper Table 1 | authors' code porosity / discs | ours-as-paper porosity | discs | RMSPE | bin RMSPE | below r_min | frozen at | wall s |")
print("|---|---|---|---|---|---|---|---|---|---|")
for s in shapes:
    runs = []
    for seed in seeds:
        d = json.load(open(f"{out}/{s}-{seed}/summary.json"))
        m = d["metrics"]
        wall = float(open(f"{out}/{s}-{seed}/wall").read())
        runs.append((m, d["paper"], d["iterations"], wall))
        rows.append(f"{s} seed {seed}: porosity {m['porosity']:.4f}, discs {m['count']}, "
                    f"RMSPE {m['rmspe']:.3f}, bin RMSPE {m['bin_rmspe']:.3f}, below r_min "
                    f"{m['smallest_over_min']:.2f}, overlaps {m['overlaps']}, outside {m['outside']}, "
                    f"iterations {d['iterations']}, frozen at {d['paper']['frozen_at']}, {wall:.1f} s")
        if m["overlaps"] or m["outside"]:
            failures.append(f"{s} seed {seed}: {m['overlaps']} overlaps, {m['outside']} outside")
    mean = lambda f: statistics.mean(f(r) for r in runs)
    por, cnt = mean(lambda r: r[0]["porosity"]), mean(lambda r: r[0]["count"])
    frozen = [r[1]["frozen_at"] for r in runs]
    a = authors.get(s)
    a_text = f"{a[0]:.3f} / {a[1]:.0f}" if a else "—"
    print(f"| {s} | {table1.get(s, '—')} | {a_text} | {por:.3f} | {cnt:.0f} | "
          f"{mean(lambda r: r[0]['rmspe']):.2f} | {mean(lambda r: r[0]['bin_rmspe']):.2f} | "
          f"{100 * mean(lambda r: r[0]['smallest_over_min']):.0f} % | "
          f"{', '.join(str(f) if f else 'no' for f in frozen)} | {mean(lambda r: r[3]):.1f} |")
    if check and a:
        if abs(por - a[0]) > 0.02:
            failures.append(f"{s}: mean porosity {por:.4f}, authors' code {a[0]} (allowed 0.02)")
        if abs(cnt - a[1]) > 0.2 * a[1]:
            failures.append(f"{s}: mean discs {cnt:.1f}, authors' code {a[1]} (allowed 20 %)")
print()
for r in rows:
    print(r)
for f in failures:
    print("FAIL:", f)
sys.exit(1 if failures else 0)
EOF
