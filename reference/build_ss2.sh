#!/usr/bin/env bash
# Builds the CGAL straight-skeleton harness reference/build/ss2 (header-only CGAL
# 5.5.1 from Debian's libcgal-dev, plus GMP/MPFR). Rebuilds only when ss2.cpp or
# this script is newer than the binary. Usage: reference/build_ss2.sh [--force]
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
src="$here/cgal/ss2.cpp"
out_dir="$here/build"
bin="$out_dir/ss2"
CXX="${CXX:-g++}"
# CGAL's filtered predicates need the FPU rounding mode respected: -frounding-math.
flags=(-std=c++17 -O2 -DNDEBUG -frounding-math -Wall -Wextra)

if [[ "${1:-}" != "--force" && -x "$bin" && "$bin" -nt "$src" && "$bin" -nt "${BASH_SOURCE[0]}" ]]; then
  exit 0
fi
if [[ ! -f /usr/include/CGAL/create_straight_skeleton_2.h ]]; then
  echo "build_ss2.sh: CGAL headers not found (apt-get install libcgal-dev libgmp-dev libmpfr-dev libboost-dev)" >&2
  exit 1
fi
mkdir -p "$out_dir"
echo "build_ss2.sh: compiling $bin" >&2
tmp="$bin.tmp.$$"
"$CXX" "${flags[@]}" "$src" -o "$tmp" -lgmp -lmpfr
mv -f "$tmp" "$bin"
