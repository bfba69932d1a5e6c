"""Speed of the package's calls from Python on one thread (issue 20's goals), measured with
pytest-benchmark; not part of the test command (no test asserts speed):

    target/py-venv/bin/python -m pip install pytest-benchmark
    RAYON_NUM_THREADS=1 target/py-venv/bin/python -m pytest crates/python/benches -q \\
        --benchmark-columns=median,iqr,rounds

Warm calls repeat the same arguments (the contexts are remembered); the array calls use
distinct redshifts, so every element is new work. Per-element figures divide the median by
the array's size.
"""

import numpy as np
import pytest

import deltac

W = deltac.Cosmology.wmap7()
PL, NFW = deltac.PowerLaw(1.0, 1.2), deltac.NFW(5.0)
N = 1000


def fresh_z(n):
    """n distinct redshifts never used before in this process (no remembered context)."""
    fresh_z.offset += 1
    return np.linspace(0.0, 3.0, n) + fresh_z.offset * 1e-9


fresh_z.offset = 0


@pytest.mark.parametrize("name,call", [
    ("bryan_norman", lambda: deltac.bryan_norman(W, 0.5)),
    ("growth", lambda: deltac.growth(W, 0.5)),
    ("top_hat_delta_c", lambda: deltac.top_hat_delta_c(W, 0.5)),
    ("delta_c analytic, warm", lambda: deltac.delta_c(W, 0.0, PL, NFW)),
    ("NFW(5.0)", lambda: deltac.NFW(5.0)),
    ("PowerLaw(1, 1.479)", lambda: deltac.PowerLaw(1.0, 1.479)),
    ("Cosmology(omega_m=0.3)", lambda: deltac.Cosmology(omega_m=0.3)),
])
def test_scalar(benchmark, name, call):
    call()
    benchmark(call)


@pytest.mark.parametrize("name,call", [
    ("bryan_norman", lambda z: deltac.bryan_norman(W, z)),
    ("growth", lambda z: deltac.growth(W, z)),
    ("top_hat_delta_c", lambda z: deltac.top_hat_delta_c(W, z)),
    ("delta_c analytic, new z_c", lambda z: deltac.delta_c(W, z, PL, NFW)),
])
def test_array_of_1000(benchmark, name, call):
    benchmark.pedantic(call, setup=lambda: ((fresh_z(N),), {}), rounds=5)
