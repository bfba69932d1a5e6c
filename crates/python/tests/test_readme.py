"""The README's Python examples are promises: each ```python block of README.md,
docs/python.md and crates/python/README.md runs as a doctest (its printed outputs must match)
and type-checks with mypy --strict against the package's stubs."""

import doctest
import re
import subprocess
import sys

import pytest

from conftest import ROOT, require

READMES = [ROOT / "README.md", ROOT / "docs" / "python.md",
           ROOT / "crates" / "python" / "README.md"]


def blocks():
    """(file, index, text) of every ```python block."""
    out = []
    for path in READMES:
        for i, m in enumerate(re.finditer(r"```python\n(.*?)```", path.read_text(), re.S)):
            out.append((path.relative_to(ROOT), i, m.group(1)))
    return out


BLOCKS = blocks()


def test_the_readmes_have_python_examples():
    assert len(BLOCKS) >= 3 and all(">>>" in text for _, _, text in BLOCKS)


@pytest.mark.parametrize("path,index,text", BLOCKS, ids=[f"{p}#{i}" for p, i, _ in BLOCKS])
def test_readme_block_runs_as_a_doctest(path, index, text, tmp_path, monkeypatch):
    monkeypatch.chdir(ROOT)
    test = doctest.DocTestParser().get_doctest(text, {}, f"{path}#{index}", str(path), 0)
    runner = doctest.DocTestRunner(optionflags=doctest.NORMALIZE_WHITESPACE | doctest.ELLIPSIS)
    runner.run(test)
    assert runner.failures == 0 and runner.tries > 0


def test_readme_examples_pass_mypy_strict(tmp_path):
    """The stubs type what the README does: floats stay floats, arrays arrays."""
    (mypy,) = require("mypy")
    del mypy
    code = []
    for _, _, text in BLOCKS:
        for line in text.splitlines():
            if line.startswith((">>> ", "... ")):
                code.append(line[4:])
    path = tmp_path / "readme_examples.py"
    path.write_text("\n".join(code) + "\n")
    done = subprocess.run([sys.executable, "-m", "mypy", "--strict", "--no-incremental",
                           str(path)], capture_output=True, text=True, cwd=tmp_path,
                          stdin=subprocess.DEVNULL)
    assert done.returncode == 0, done.stdout + done.stderr
