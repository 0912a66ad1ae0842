#!/usr/bin/env bash
# `--method paper` and `--method ours` on every embedded shape and seeds 1-3
# (PAPER_SEEDS, PAPER_SHAPES to change them; paper: 3000 iterations, stopped at the
# freeze); prints a markdown table of the seed means beside the paper's Table 1 and the
# authors' code (run with the same PSD, figures from issue 19), and one line per run.
# Each time is the whole command's wall time.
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
methods="paper"
[[ $check == 1 ]] || methods="paper ours"
for s in $shapes; do
  for seed in $seeds; do
    for m in $methods; do
      start=$EPOCHREALTIME
      ./target/release/powerpack sample "$s" --method "$m" --seed "$seed" --quiet \
        --out "$out/$m/$s-$seed" >/dev/null
      python3 -c "print($EPOCHREALTIME - $start)" >"$out/$m/$s-$seed/wall"
    done
  done
done
python3 - "$out" "$check" "$shapes" "$seeds" <<'EOF'
import json, os, statistics, sys
out, check, shapes, seeds = sys.argv[1], sys.argv[2] == "1", sys.argv[3].split(), sys.argv[4].split()
# The paper's Table 1 (its own method) and the authors' code run here with eq. 10's
# masses, 3000 iterations (issue 19; cow: mean of seeds 1 and 2).
table1 = {"bunny": 0.124, "dragon": 0.18, "horse": 0.16, "woody": 0.161, "teapot": 0.164,
          "spot": 0.168, "cow": 0.17}
authors = {"cow": (0.1755, 441.5), "bunny": (0.160, 909)}
rows, failures = [], []
# Authors' code per seed: (porosity, discs, RMSPE, bin RMSPE, below r_min, wall s).
authors_runs = {"cow": "seed 1: 0.179 · 448 · 0.34 · 0.40 · 30 % · 299 s; seed 2: 0.172 · 435 · 0.36 · 0.32 · 29 %",
                "bunny": "seed 1: 0.160 · 909 · 0.29 · 0.41 · 28 % · 564 s on one core"}
def load(method, s, seed):
    d = json.load(open(f"{out}/{method}/{s}-{seed}/summary.json"))
    return d, float(open(f"{out}/{method}/{s}-{seed}/wall").read())
def cell(runs, paper):
    mean = lambda f: statistics.mean(f(r) for r in runs)
    text = (f"{mean(lambda r: r[0]['metrics']['porosity']):.3f} · {mean(lambda r: r[0]['metrics']['count']):.0f} · "
            f"{mean(lambda r: r[0]['metrics']['rmspe']):.2f} · {mean(lambda r: r[0]['metrics']['bin_rmspe']):.2f}")
    if paper:
        text += f" · {100 * mean(lambda r: r[0]['metrics']['smallest_over_min']):.0f} %"
    return text + f" · {mean(lambda r: r[1]):.1f} s"
with_ours = os.path.isdir(f"{out}/ours")
print("Cells: porosity · discs · RMSPE · bin RMSPE (· share below r_min) · wall time; `paper` and `ours`: means of seeds " + ", ".join(seeds) + ".")
print()
print("| shape | paper's Table 1 | authors' code | `paper` | `paper` froze at | " + ("`ours` |" if with_ours else ""))
print("|---|---|---|---|---|" + ("---|" if with_ours else ""))
for s in shapes:
    runs = [load("paper", s, seed) for seed in seeds]
    for seed, (d, wall) in zip(seeds, runs):
        m = d["metrics"]
        rows.append(f"{s} seed {seed}: porosity {m['porosity']:.4f}, discs {m['count']}, "
                    f"RMSPE {m['rmspe']:.3f}, bin RMSPE {m['bin_rmspe']:.3f}, below r_min "
                    f"{m['smallest_over_min']:.2f}, overlaps {m['overlaps']}, outside {m['outside']}, "
                    f"iterations {d['iterations']}, frozen at {d['paper']['frozen_at']}, {wall:.1f} s")
        if m["overlaps"] or m["outside"]:
            failures.append(f"{s} seed {seed}: {m['overlaps']} overlaps, {m['outside']} outside")
    frozen = ", ".join(str(r[0]["paper"]["frozen_at"] or "no") for r in runs)
    ours = ""
    if with_ours:
        ours = cell([load("ours", s, seed) for seed in seeds], False) + " |"
    print(f"| {s} | {table1.get(s, '—')} | {authors_runs.get(s, '—')} | {cell(runs, True)} | {frozen} | {ours}")
    a = authors.get(s)
    por = statistics.mean(r[0]["metrics"]["porosity"] for r in runs)
    cnt = statistics.mean(r[0]["metrics"]["count"] for r in runs)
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
