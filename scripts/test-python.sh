#!/usr/bin/env bash
# The Python half of the README's test command (`cargo test --workspace --release && bash
# scripts/test-python.sh`): the Python package installed into a fresh virtual environment and
# its pytest suite. Exits non-zero on any failure, including a pytest run that collects no
# test. Needs no terminal (CI=true, no stdin).
set -euo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)

echo "== the deltac binary the Python tests compare against"
cargo build --release -p deltac-cli
export DELTAC_CLI="$root/target/release/deltac"

echo "== Python: fresh virtual environment target/py-venv"
python=${PYTHON:-python3}
venv="$root/target/py-venv"
rm -rf "$venv"
"$python" -m venv "$venv"
"$venv/bin/python" -m pip install --quiet --upgrade pip </dev/null
"$venv/bin/python" -m pip install --quiet ./crates/python pytest numpy matplotlib scipy </dev/null

echo "== pytest crates/python/tests"
export MPLBACKEND=Agg
status=0
"$venv/bin/python" -m pytest -ra crates/python/tests </dev/null || status=$?
if [ "$status" -eq 5 ]; then
  echo "test-python: pytest collected no test" >&2
  exit 1
fi
exit "$status"
