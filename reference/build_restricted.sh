#!/usr/bin/env bash
# Builds the CGAL restricted-power-diagram harness reference/build/restricted (header-only CGAL
# 5.5.1 from Debian's libcgal-dev, plus GMP/MPFR). Rebuilds only when restricted.cpp or
# this script is newer than the binary. Usage: reference/build_restricted.sh [--force]
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
src="$here/cgal/restricted.cpp"
out_dir="$here/build"
bin="$out_dir/restricted"
CXX="${CXX:-g++}"
# CGAL's filtered predicates need the FPU rounding mode respected: -frounding-math.
# -Wno-array-bounds: g++ 12 reports a false positive inside CGAL's polyline traits.
flags=(-std=c++17 -O2 -DNDEBUG -frounding-math -Wall -Wextra -Wno-array-bounds)

if [[ "${1:-}" != "--force" && -x "$bin" && "$bin" -nt "$src" && "$bin" -nt "${BASH_SOURCE[0]}" ]]; then
  exit 0
fi
if [[ ! -f /usr/include/CGAL/Boolean_set_operations_2.h ]]; then
  echo "build_restricted.sh: CGAL headers not found (apt-get install libcgal-dev libgmp-dev libmpfr-dev libboost-dev)" >&2
  exit 1
fi
mkdir -p "$out_dir"
echo "build_restricted.sh: compiling $bin" >&2
tmp="$bin.tmp.$$"
"$CXX" "${flags[@]}" "$src" -o "$tmp" -lgmp -lmpfr
mv -f "$tmp" "$bin"
