#!/usr/bin/env bash
# Builds the CGAL 6 weighted straight-skeleton harness reference/build/ss2w.
#
# Debian bookworm's CGAL 5.5 has no weighted skeleton, so this fetches Debian trixie's
# header-only libcgal-dev 6.0.1 into reference/build/cgal6/ (once; reference/build/ is
# gitignored) and compiles against its headers, with the system's boost, GMP and MPFR.
# Rebuilds only when ss2w.cpp or this script is newer than the binary.
# Usage: reference/build_ss2w.sh [--force]
# Exit status: 0 built or up to date, 1 compile error or a .deb that is not the pinned
# one, 3 the .deb could not be fetched (reference/ci_checks.sh, and so CI, fails then).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
src="$here/cgal/ss2w.cpp"
out_dir="$here/build"
bin="$out_dir/ss2w"
cgal_dir="$out_dir/cgal6"
deb_url="http://deb.debian.org/debian/pool/main/c/cgal/libcgal-dev_6.0.1-1_amd64.deb"
deb="$cgal_dir/libcgal-dev_6.0.1-1_amd64.deb"
deb_sha256=462110b9e0779ff7a214bb4c1048c0dee475c1522a0ba293d9fd6c7600ace777
include="$cgal_dir/root/usr/include"
CXX="${CXX:-g++}"
# CGAL's filtered predicates need the FPU rounding mode respected: -frounding-math.
# No -DNDEBUG (unlike build_ss2.sh): CGAL 6.0.1's weighted builder trips its own
# assertions on some input (Straight_skeleton_builder_2.h:722, CreateTrisegment), which
# then ends in "no skeleton"; without them it crashes (SIGSEGV) on the same input.
flags=(-std=c++17 -O2 -frounding-math -Wall -Wextra)

if [[ "${1:-}" != "--force" && -x "$bin" && "$bin" -nt "$src" && "$bin" -nt "${BASH_SOURCE[0]}" ]]; then
  exit 0
fi
if [[ ! -f "$include/CGAL/create_weighted_straight_skeleton_2.h" ]]; then
  mkdir -p "$cgal_dir"
  if [[ ! -f "$deb" ]]; then
    echo "build_ss2w.sh: fetching $deb_url" >&2
    if ! curl -fsSL --retry 5 --retry-delay 5 --connect-timeout 20 -o "$deb.part" "$deb_url"; then
      rm -f "$deb.part"
      echo "build_ss2w.sh: cannot fetch $deb_url" >&2
      exit 3
    fi
    if ! echo "$deb_sha256  $deb.part" | sha256sum --check --quiet; then
      rm -f "$deb.part"
      echo "build_ss2w.sh: $deb_url is not the pinned libcgal-dev 6.0.1-1" >&2
      exit 1
    fi
    mv -f "$deb.part" "$deb"
  fi
  rm -rf "$cgal_dir/root"
  dpkg -x "$deb" "$cgal_dir/root"
fi
grep -q "^#define CGAL_VERSION 6\." "$include/CGAL/version.h" ||
  { echo "build_ss2w.sh: $include is not CGAL 6" >&2; exit 1; }
mkdir -p "$out_dir"
echo "build_ss2w.sh: compiling $bin" >&2
tmp="$bin.tmp.$$"
"$CXX" "${flags[@]}" -isystem "$include" "$src" -o "$tmp" -lgmp -lmpfr
mv -f "$tmp" "$bin"
