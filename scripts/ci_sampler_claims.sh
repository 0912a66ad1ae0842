#!/usr/bin/env bash
# The sampler's README claims at the default seed, asserted (run by .ci/run):
#   * `ours` (default options): mean porosity over the 7 embedded shapes <= 0.13, every
#     shape <= 0.16, per-particle size RMSPE <= 10 % and bin RMSPE <= 5 % on every shape,
#     0 overlaps and 0 discs outside;
#   * `ours` is the densest method on every shape: below the poisson, sph and front
#     baselines run here, and below the porosity the paper's Table 1 publishes for its
#     own method (src/baselines/table.rs, paper_table1). The paper method itself is not
#     run (slow, and being rewritten); its published figures stand in for it.
# Runs `powerpack table --methods ours,poisson,sph,front` (about a minute on 2 busy
# cores). SEED (default 1) picks another seed, POWERPACK a prebuilt binary.
# Exit 0 when every claim holds, 1 otherwise (each failing claim is printed).
set -euo pipefail
cd "$(dirname "$0")/.."
if [ -z "${POWERPACK:-}" ]; then
  cargo build --release --quiet
  POWERPACK=target/release/powerpack
fi
seed="${SEED:-1}"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$POWERPACK" table --methods ours,poisson,sph,front --seed "$seed" --out "$work" >/dev/null
python3 - "$work/table.json" "$seed" <<'PY'
import json, sys
rows = json.load(open(sys.argv[1]))
seed = sys.argv[2]
shapes = ["bunny", "dragon", "horse", "woody", "teapot", "spot", "cow"]
# The paper's Table 1 porosity of its own method (src/baselines/table.rs, paper_table1).
paper_t1 = {"dragon": 0.18, "horse": 0.16, "woody": 0.161, "teapot": 0.164,
            "spot": 0.168, "cow": 0.17, "bunny": 0.124}
by = {(r["shape"], r["method"]): r["metrics"] for r in rows}
fails = []
def check(ok, what):
    if not ok:
        fails.append(what)
for s in shapes:
    for m in ["ours", "poisson", "sph", "front"]:
        check((s, m) in by, f"{s}: no {m} row")
if fails:
    print("\n".join("FAIL: " + f for f in fails)); sys.exit(1)
ours = {s: by[(s, "ours")] for s in shapes}
mean = sum(ours[s]["porosity"] for s in shapes) / len(shapes)
check(mean <= 0.13, f"mean porosity of ours {mean:.4f} > 0.13")
for s in shapes:
    o = ours[s]
    p = o["porosity"]
    check(p <= 0.16, f"{s}: ours porosity {p:.4f} > 0.16")
    check(o["rmspe"] <= 0.10, f"{s}: ours per-particle RMSPE {o['rmspe']:.4f} > 0.10")
    check(o["bin_rmspe"] <= 0.05, f"{s}: ours bin RMSPE {o['bin_rmspe']:.4f} > 0.05")
    check(o["overlaps"] == 0 and o["outside"] == 0 and o["invalid"] == 0,
          f"{s}: ours has overlaps {o['overlaps']}, outside {o['outside']}, invalid {o['invalid']}")
    for m in ["poisson", "sph", "front"]:
        q = by[(s, m)]["porosity"]
        check(p < q, f"{s}: ours {p:.4f} is not denser than {m} {q:.4f}")
    check(p < paper_t1[s], f"{s}: ours {p:.4f} is not denser than the paper's published {paper_t1[s]}")
print(f"sampler claims, seed {seed}: ours mean porosity {mean:.4f}; per shape "
      + ", ".join(f"{s} {ours[s]['porosity']:.4f}" for s in shapes))
for f in fails:
    print("FAIL: " + f)
sys.exit(1 if fails else 0)
PY
