#!/usr/bin/env bash
# A release wheel of the Python package for real machines: manylinux2014 (glibc 2.17, x86-64),
# stripped, built with maturin through zig (which links against the old glibc, whatever this
# machine's is), then checked by auditwheel. Writes target/wheels/deltac-*.whl. Needs only
# Python 3 and the package registries (maturin, ziglang and auditwheel come from PyPI into
# target/wheel-venv). Not part of the test command: it is a release step.
set -euo pipefail
cd "$(dirname "$0")/.."
venv=target/wheel-venv
python=${PYTHON:-python3}
[ -x "$venv/bin/python" ] || "$python" -m venv "$venv"
"$venv/bin/python" -m pip install --quiet --upgrade pip </dev/null
"$venv/bin/python" -m pip install --quiet "maturin>=1.5,<2" ziglang auditwheel </dev/null
rm -f target/wheels/deltac-*.whl
PATH="$(pwd)/$venv/bin:$PATH" "$venv/bin/maturin" build --release --strip --zig --compatibility manylinux2014 \
  --manifest-path crates/python/Cargo.toml --out target/wheels </dev/null
wheel=$(ls target/wheels/deltac-*.whl)
echo "== auditwheel show $wheel"
"$venv/bin/auditwheel" show "$wheel" | tee target/wheels/auditwheel.txt
grep -q 'manylinux_2_17_x86_64' target/wheels/auditwheel.txt || {
  echo "build-wheel: auditwheel does not accept $wheel as manylinux2014" >&2
  exit 1
}
ls -l "$wheel"
