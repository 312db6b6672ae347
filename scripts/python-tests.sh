#!/usr/bin/env bash
# The up-tplan engine's tests: build the wheel (maturin, `bindings = "bin"`),
# install it into a fresh virtual environment with Unified Planning and
# pytest from PyPI, and run `python/tests` there. Called by `.ci/run`; needs
# Rust, Python 3 (>= 3.9) with venv and pip, and PyPI.
#
# The wheel's binary is built with the `wheel` profile (root Cargo.toml:
# opt-level 1, no debug info: the quickest build fit for the tests; the
# `test` profile cannot be used, cargo builds a test harness with it); set
# UP_TPLAN_PROFILE=release for a release wheel.
set -euo pipefail
cd "$(dirname "$0")/.."
python=${PYTHON:-python3}
profile=${UP_TPLAN_PROFILE:-wheel}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

"$python" -m venv "$work/build"
"$work/build/bin/pip" install --quiet --disable-pip-version-check "maturin>=1.5,<2"
# maturin reads python/pyproject.toml (which points at the root Cargo.toml).
(cd python && "$work/build/bin/maturin" build --quiet --profile "$profile" -o "$work/wheels")

"$python" -m venv "$work/venv"
"$work/venv/bin/pip" install --quiet --disable-pip-version-check "$work"/wheels/up_tplan-*.whl "pytest>=7"
# Run from the tests folder so `up_tplan` is imported from the installed
# wheel, never from python/src.
cd python/tests
"$work/venv/bin/python" -m pytest -q -p no:cacheprovider .
