#!/usr/bin/env bash
# Every check: formatting, clippy, API docs without broken links, Rust tests (heavy ones in
# release), Python validation.
set -euo pipefail
cd "$(dirname "$0")/.."
cargo fmt --all -- --check
cargo clippy --workspace --all-targets -- -D warnings
RUSTDOCFLAGS="-D warnings" cargo doc --workspace --no-deps
cargo test --workspace --release
if [ -d validation ] && ls validation/test_*.py >/dev/null 2>&1; then
  cargo build --release --bin magsheet
  MAGSHEET_BIN="$PWD/target/release/magsheet" validation/.venv/bin/python -m pytest -q validation
fi
