"""The examples/ script runs with the installed package and writes its figure."""

import subprocess
import sys


def test_example_script_writes_a_png(repo, tmp_path):
    out = tmp_path / "delta_c_of_z.png"
    done = subprocess.run([sys.executable, str(repo / "examples" / "delta_c_of_z.py"), str(out)],
                          capture_output=True, text=True, cwd=tmp_path, stdin=subprocess.DEVNULL)
    assert done.returncode == 0, done.stderr
    data = out.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    assert len(data) > 20_000, "a figure with lines and labels, not an empty canvas"
