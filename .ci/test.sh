#!/usr/bin/env bash
# Every check: formatting, clippy, API docs without broken links, Rust tests (heavy ones in
# release), the Python package (built once in release) and the Python validation.
set -euo pipefail
cd "$(dirname "$0")/.."
cargo fmt --all -- --check
cargo clippy --workspace --all-targets -- -D warnings
RUSTDOCFLAGS="-D warnings" cargo doc --workspace --no-deps
cargo test --workspace --release
if [ -d validation ] && ls validation/test_*.py >/dev/null 2>&1; then
  cargo build --release --bin magsheet
  if [ -d python ]; then
    # The Python package, built once in release as `pip install ./python` builds it (with the
    # venv's pinned maturin), into target/python: the binding tests import it from there.
    rm -rf target/python
    PATH="$PWD/validation/.venv/bin:$PATH" validation/.venv/bin/pip install -q \
      --no-build-isolation --no-deps --target target/python ./python
    export PYTHONPATH="$PWD/target/python${PYTHONPATH:+:$PYTHONPATH}"
  fi
  MAGSHEET_BIN="$PWD/target/release/magsheet" validation/.venv/bin/python -m pytest -q validation
fi
