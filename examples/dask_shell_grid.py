"""A grid of shell-code runs mapped over a dask.distributed cluster.

Each task is one shell simulation (App. C) of a power-law peak whose shells cross before
turn-around, virializing into an NFW halo; dask ships deltac's immutable profiles to the
workers and their ``Collapse`` results back (both pickle). On a laptop the cluster is a
``LocalCluster``; on a cluster, point ``Client`` at the scheduler instead. Each task runs on
one thread (``threads=1``): dask's workers are the parallelism. Run from anywhere:

    python examples/dask_shell_grid.py
"""

from typing import Dict, List, Tuple

import numpy as np

import deltac

COSMOLOGY = deltac.Cosmology.wmap7()
#: A reduced resolution (the paper's is 10⁴ shells, safety 10⁻⁴), seconds per run.
SHELLS = deltac.Shells(count=400, safety=3e-3)
#: β × central ratio: every central ratio is above the no-crossing limit (1.479).
GRID: List[Tuple[float, float]] = [(b, c) for b in (0.5, 1.0, 2.0) for c in (2.0, 3.0)]


def one_run(beta: float, central_ratio: float) -> deltac.Collapse:
    """One shell simulation, Δ_c from its energies beside the identity's."""
    return deltac.collapse(COSMOLOGY, 0.0, deltac.PowerLaw(beta, central_ratio),
                           deltac.NFW(5.0), method="shells", shells=SHELLS, threads=1)


def main(workers: int = 2) -> Dict[Tuple[float, float], deltac.Collapse]:
    from dask.distributed import Client, LocalCluster

    with LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                      dashboard_address=None) as cluster, Client(cluster) as client:
        futures = client.map(one_run, *zip(*GRID))
        results = client.gather(futures)
    table = dict(zip(GRID, results))
    print(f"{'β':>4} {'C':>4} {'Δ_c shells':>11} {'Δ_c identity':>13} {'steps':>8}")
    for (beta, ratio), r in table.items():
        print(f"{beta:4g} {ratio:4g} {r.delta_c:11.4f} {r.delta_c_identity:13.4f} {r.steps:8d}")
    errors = np.array([r.delta_c / r.delta_c_identity - 1 for r in table.values()])
    print(f"largest |Δ_c/Δ_c,identity − 1| at {SHELLS.count} shells: {np.max(np.abs(errors)):.2e}")
    return table


if __name__ == "__main__":
    main()
