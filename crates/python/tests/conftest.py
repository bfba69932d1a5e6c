"""Shared fixtures: the `deltac` binary the Python results are compared against, the
repository root, and bit-for-bit comparison of results.json points."""

import importlib
import importlib.util
import json
import math
import os
import pathlib
import subprocess
import sys

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[3]


@pytest.fixture(scope="session")
def repo() -> pathlib.Path:
    return ROOT


@pytest.fixture(scope="session")
def cli() -> str:
    """The CLI binary: $DELTAC_CLI (set by scripts/test-python.sh), else target/release/deltac."""
    path = os.environ.get("DELTAC_CLI") or str(ROOT / "target" / "release" / "deltac")
    if not os.path.isfile(path):
        pytest.fail(f"no deltac binary at {path}: run `cargo build --release -p deltac-cli` "
                    "or set DELTAC_CLI (scripts/test-python.sh does)")
    return path


def run_cli(cli: str, run_file: pathlib.Path, out: pathlib.Path, *flags: str):
    """`deltac run FILE --out OUT --no-plots --quiet`; the points of its results.json."""
    done = subprocess.run([cli, "run", str(run_file), "--out", str(out), "--no-plots",
                           "--quiet", *flags], capture_output=True, text=True, check=False,
                          stdin=subprocess.DEVNULL)
    assert done.returncode == 0, done.stderr
    with open(out / "results.json", encoding="utf-8") as f:
        return json.load(f)["points"]


def same_bits(a, b) -> bool:
    """Equal as results.json values: floats bit for bit (float.hex), the rest by ==."""
    if isinstance(a, float) or isinstance(b, float):
        return (isinstance(a, float) and isinstance(b, float)
                and (a.hex() == b.hex() or (math.isnan(a) and math.isnan(b))))
    return type(a) is type(b) and a == b


def assert_same_points(got, want) -> None:
    """Two lists of results.json points: the same keys in the same order (the output
    contract's), values bit for bit."""
    assert len(got) == len(want)
    for i, (g, w) in enumerate(zip(got, want)):
        assert list(g) == list(w), f"point {i}: columns differ"
        bad = [(k, g[k], w[k]) for k in w if not same_bits(g[k], w[k])]
        assert not bad, f"point {i}: {bad}"


def toml_text(table) -> str:
    """A run-file table (dict of sections of scalars and lists) as TOML text."""
    def value(v):
        if isinstance(v, bool):
            return "true" if v else "false"
        if isinstance(v, str):
            return json.dumps(v)
        if isinstance(v, (list, tuple)):
            return "[" + ", ".join(value(x) for x in v) + "]"
        return repr(v)
    lines = []
    for section, keys in table.items():
        lines.append(f"[{section}]")
        lines += [f"{k} = {value(v)}" for k, v in keys.items()]
        lines.append("")
    return "\n".join(lines)


def csv_bytes(path: pathlib.Path) -> bytes:
    """A results.csv, whole: its bytes depend on the physics only (no wall time)."""
    return path.read_bytes()


def require(*modules: str, packages=None):
    """The modules, installed with pip into this interpreter if missing (`packages`: the pip
    names, default the modules'); the test is skipped, with the reason, when the registry
    cannot be reached or the install fails."""
    missing = [m for m in modules if importlib.util.find_spec(m) is None]
    if missing:
        names = packages or missing
        try:
            done = subprocess.run([sys.executable, "-m", "pip", "install", "--quiet", *names],
                                  capture_output=True, text=True, timeout=900,
                                  stdin=subprocess.DEVNULL)
        except subprocess.TimeoutExpired:
            pytest.skip(f"pip install {' '.join(names)} timed out: registry unreachable?")
        if done.returncode != 0:
            last = (done.stderr.strip().splitlines() or ["no message"])[-1]
            pytest.skip(f"pip install {' '.join(names)} failed (registry unreachable?): {last}")
        importlib.invalidate_caches()
    return [importlib.import_module(m) for m in modules]
