#!/usr/bin/env bash
# The Python package as a user gets it: build the wheel with maturin, install it into a
# fresh venv with the test dependencies, run pytest (no tests collected is exit code 5:
# a failure here), then lint the bindings crate.
set -euo pipefail
cd "$(dirname "$0")/.."
root=$PWD
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cargo build --release --quiet   # the CLI, which a test compares with the module
python3 -m venv "$work/venv"
py="$work/venv/bin/python"
"$py" -m pip install --quiet --upgrade pip
"$py" -m pip install --quiet "maturin>=1.9.4,<2"
"$work/venv/bin/maturin" build --release --quiet -m python/Cargo.toml -o "$work/dist"
"$py" -m pip install --quiet "$work"/dist/powerpack-*.whl "pytest>=7" "hypothesis>=6" "scipy>=1.10" "shapely>=2" "matplotlib>=3.6"
# Outside the source tree, so that the installed package is the one imported.
(cd "$work" && MPLBACKEND=Agg "$py" -m pytest -q -p no:cacheprovider "$root/python/tests")
cargo clippy --quiet -p powerpack-python --all-targets -- -D warnings
