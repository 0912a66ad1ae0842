#!/usr/bin/env bash
# Live differential check of powerpack's weighted straight skeleton against CGAL 6.
#
#   reference/live_check_ss2w.sh POWERPACK_BIN [SEED] [COUNT]
#
# Generates COUNT (default 20) random weighted integer star polygons, weights in
# {1, 2, 3}, about a quarter with a hole (gen_ss2w_cases.py --random SEED --holes
# $SS2W_HOLES, default 0.25, --weight-choices $SS2W_WEIGHTS, default 1,2,3; SEED
# defaults to the current time). On each it runs
#   reference/build/ss2w CASE.wpoly                      (CGAL 6, times in our convention)
#   POWERPACK_BIN skeleton --polygon CASE.json --weights CASE.w --nodes ours.nodes
# and then compares the sets of distinct event nodes with the ignored Rust test
# batch_against_cgal_outputs (tests/skeleton_weighted_cgal.rs, run in release mode on
# the cases/ folder): clustered within 1e-7 times the polygon's extent in position and
# time, ours must build, validate, be checked exactly and make no float decision, and
# every difference must have that test's catch_up_signature (the known difference: the
# first differing node comes exactly when the offset lines of two parallel edges of one
# direction and different weights coincide, at a node both have, where ours starts an arc
# on a wall: a fast front catching up with a slower one; we keep both with a step, CGAL
# ends one of the two faces; see reference/README.md). That one definition is the only
# matcher: this script only runs the programs, and prints that test's summary and the
# disagreements without the signature (SS2W_KEEP=1 and the test on cases/ list them all).
# CGAL 6.0.1 builds no skeleton when two consecutive edges are collinear with different
# weights (an assertion in its builder, see build_ss2w.sh), and on a few other cases; it
# can also run away (each run is limited to 60 s and 2 GiB, as that was seen): such
# cases are not compared (the CLI run of ours must still succeed, and the Rust test
# builds and validates ours on them too). Exit 0 if every compared case agrees or
# differs in the known way, 1 on another disagreement or a powerpack failure, 2 on a
# setup error, 3 if CGAL 6 cannot be fetched (callers decide; .ci/run fails then).
# The temporary directory is kept (and printed) when something fails, or always with
# SS2W_KEEP=1: its cases/ folder holds NAME.wpoly and NAME.cgal.
set -uo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"

if [[ $# -lt 1 || $# -gt 3 || "$1" == "-h" || "$1" == "--help" ]]; then
  echo "usage: $0 POWERPACK_BIN [SEED] [COUNT]" >&2
  exit 2
fi
bin="$1"
seed="${2:-$(date +%s)}"
count="${3:-20}"
for v in "$seed" "$count"; do
  [[ "$v" =~ ^[0-9]+$ ]] || { echo "live_check_ss2w: SEED and COUNT must be non-negative integers, got '$v'" >&2; exit 2; }
done
[[ -x "$bin" && ! -d "$bin" ]] || { echo "live_check_ss2w: $bin is not an executable file" >&2; exit 2; }
command -v python3 >/dev/null 2>&1 || { echo "live_check_ss2w: python3 not found" >&2; exit 2; }
rc=0
"$here/build_ss2w.sh" || rc=$?
if [[ $rc -eq 3 ]]; then
  echo "live_check_ss2w: cannot fetch CGAL 6" >&2
  exit 3
elif [[ $rc -ne 0 ]]; then
  echo "live_check_ss2w: building the CGAL harness failed" >&2
  exit 2
fi
tmp="$(mktemp -d "${TMPDIR:-/tmp}/live_check_ss2w.XXXXXX")"
python3 "$here/gen_ss2w_cases.py" --random "$seed" --count "$count" --holes "${SS2W_HOLES:-0.25}" \
  --weight-choices "${SS2W_WEIGHTS:-1,2,3}" --out "$tmp/cases" >/dev/null ||
  { echo "live_check_ss2w: case generation failed" >&2; rm -rf "$tmp"; exit 2; }

python3 - "$here/build/ss2w" "$bin" "$tmp" "$seed" <<'PY'
import glob, json, math, os, resource, subprocess, sys

# CGAL can run away on some input (minutes, gigabytes: seen on a hole case rotated):
# every harness run gets a time and an address-space limit.
CGAL_SECONDS = float(os.environ.get("SS2W_CGAL_SECONDS", "60"))
CGAL_BYTES = 2 << 30


def limit_memory():
    resource.setrlimit(resource.RLIMIT_AS, (CGAL_BYTES, CGAL_BYTES))


def run_cgal(path):
    """(status, stdout): status 0 ok, 2 no skeleton, 'hung' or a negative signal."""
    try:
        c = subprocess.run([harness, path], capture_output=True, text=True,
                           timeout=CGAL_SECONDS, preexec_fn=limit_memory)
    except subprocess.TimeoutExpired:
        return "hung", ""
    return c.returncode, (c.stdout if c.returncode == 0 else c.stderr)

harness, binary, tmp, seed = sys.argv[1:5]


def read_wpoly(path):
    rings, weights = [[]], []
    for line in open(path):
        f = line.split("#")[0].split()
        if not f:
            continue
        if f[0] == "hole":
            rings.append([])
            continue
        x, y, w = map(float, f)
        rings[-1].append((x, y))
        weights.append(w)
    return rings, weights


def has_step(rings, weights):
    start = 0
    for r in rings:
        n = len(r)
        for i in range(n):
            a, b, c = r[i - 1], r[i], r[(i + 1) % n]
            if (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]) == 0 and \
                    weights[start + (i - 1) % n] != weights[start + i]:
                return True
        start += n
    return False


ran = cgal_step = cgal_other = bad = 0
for path in sorted(glob.glob(os.path.join(tmp, "cases", "*.wpoly"))):
    name = os.path.basename(path)[:-6]
    rings, weights = read_wpoly(path)
    holes = len(rings) - 1
    step = has_step(rings, weights)
    status, out = run_cgal(path)
    with open(os.path.join(tmp, "cases", name + ".cgal"), "w") as f:
        f.write(out if status == 0 else "cgal built no skeleton\n")
    if status not in (0, 2, "hung") and not (isinstance(status, int) and status < 0):
        print(f"FAIL  {name}: the CGAL harness failed (status {status}): {out.strip()}")
        bad += 1
        continue
    poly = os.path.join(tmp, name + ".json")
    with open(poly, "w") as f:
        json.dump({"outer": [list(p) for p in rings[0]], "holes": [[list(p) for p in h] for h in rings[1:]]}, f)
    wfile = os.path.join(tmp, name + ".w")
    with open(wfile, "w") as f:
        f.write(" ".join(repr(w) for w in weights) + "\n")
    ours_path = os.path.join(tmp, name + ".ours")
    o = subprocess.run([binary, "skeleton", "--polygon", poly, "--weights", wfile, "--nodes", ours_path],
                       capture_output=True, text=True)
    if o.returncode != 0:
        print(f"FAIL  {name}: powerpack skeleton failed: {o.stderr.strip()}")
        bad += 1
        continue
    if status != 0:
        # Not compared; ours built and validated above.
        what = {2: "built no skeleton", "hung": f"ran over {CGAL_SECONDS:g} s"}.get(
            status, f"died (signal {-status if isinstance(status, int) else status}, "
                    f"{CGAL_BYTES >> 30} GiB limit)")
        if step and status == 2:
            cgal_step += 1
        else:
            print(f"CGAL-FAILED  {name} ({holes} holes, step: {step}): CGAL {what}")
            cgal_other += 1
        continue
    ran += 1
print(f"live_check_ss2w: seed {seed}: {ran + cgal_step + cgal_other + bad} cases; CGAL built a "
      f"skeleton for {ran}, none for {cgal_step} with collinear edges of different weights and "
      f"{cgal_other} others; {bad} failed to run")
sys.exit(1 if bad else 0)
PY
status=$?
if [[ $status -eq 0 ]]; then
  # The comparison: one definition of agreement and of the known difference.
  (cd "$here/.." && SS2W_BATCH="$tmp/cases" cargo test --release --quiet --test skeleton_weighted_cgal \
    batch_against_cgal_outputs -- --ignored --exact --nocapture 2>&1) |
    grep -E '^(DIFFER .*known difference: None|OURS FAILED|NOT EXACT|[0-9]+ cases:|thread|  left|  right|assertion)' |
    sed 's/^/live_check_ss2w: /'
  status=${PIPESTATUS[0]}
  [[ $status -eq 0 ]] || echo "live_check_ss2w: batch_against_cgal_outputs failed" >&2
fi
if [[ $status -ne 0 || -n "${SS2W_KEEP:-}" ]]; then
  echo "live_check_ss2w: inputs and outputs kept in $tmp" >&2
  [[ $status -ne 0 ]] && exit 1
  exit 0
fi
rm -rf "$tmp"
