"""Speed of the Python module against the Rust it wraps, side by side in one run.

1. `regular_triangulation` on N numpy points (default 1e6; weights random, ~1 % hidden)
   against the Rust build alone: `powerpack triangulate --stats`'s `build_seconds` on
   the same points (the CLI's parse and check are not counted). Goal: <= 1.1x.
2. `sample("bunny")` against the whole `powerpack sample bunny` process (which also
   writes its files). Goal: within 5 %.

Triangulation: `--reps` (default 7) paired runs, alternating, median of the ratios;
sample: best of `--reps` each. Run from the repository root after
`cargo build --release` and `pip install ./python`:
`python python/benchmarks/bench.py [--n N] [--reps K]`.
"""

import argparse
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

import powerpack

ROOT = Path(__file__).resolve().parents[2]
CLI = ROOT / "target" / "release" / "powerpack"


def best(f, reps):
    times = []
    for _ in range(reps):
        t0 = time.perf_counter()
        f()
        times.append(time.perf_counter() - t0)
    return min(times)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--n", type=int, default=1_000_000)
    ap.add_argument("--reps", type=int, default=7)
    a = ap.parse_args()
    rng = np.random.default_rng(1)
    pts = rng.random((a.n, 2))
    # About 1 % hidden at this density (as reference/bench_rt2.sh's weighted mode).
    w = rng.random(a.n) * (0.15 / a.n)
    with tempfile.TemporaryDirectory() as tmp:
        f = Path(tmp) / "points.txt"
        np.savetxt(f, np.column_stack([pts, w]), fmt="%.17g")
        # Paired runs, alternating, so that load hits both alike: the median of the ratios.
        ratios, pys, rusts = [], [], []
        for _ in range(a.reps):
            out = subprocess.run(
                [str(CLI), "triangulate", "--input", str(f), "--output", "/dev/null", "--stats"],
                capture_output=True, text=True, check=True,
            ).stderr
            rust = float(next(l.split()[1] for l in out.splitlines() if l.startswith("build_seconds")))
            py = best(lambda: powerpack.regular_triangulation(pts, w), 1)
            ratios.append(py / rust)
            pys.append(py)
            rusts.append(rust)
        t = powerpack.regular_triangulation(pts, w)
        print(f"regular_triangulation, {a.n} points ({len(t.hidden)} hidden), {a.reps} paired runs: "
              f"Python median {statistics.median(pys):.3f} s, Rust build alone median "
              f"{statistics.median(rusts):.3f} s, median ratio {statistics.median(ratios):.3f} "
              f"(range {min(ratios):.3f}-{max(ratios):.3f}; goal <= 1.1)")
        cli = best(lambda: subprocess.run([str(CLI), "sample", "bunny", "--quiet", "--out", tmp + "/run"],
                                          check=True, capture_output=True), a.reps)
        mod = best(lambda: powerpack.sample("bunny"), a.reps)
        print(f"sample('bunny'): Python {mod:.3f} s, CLI process {cli:.3f} s, ratio {mod / cli:.3f} (goal within 5 %)")


if __name__ == "__main__":
    sys.exit(main())
