"""deltac: the virialization overdensity Δ_c of dark-matter halos under spherical collapse.

Rubin & Loeb, "The virialization density of peaks with general density profiles under
spherical collapse": a peak with an initial profile δ̄_i(x) turns around, then virializes
into a halo with profile ϱ(w). Energy conservation and the virial theorem give R_vir/R_ta
(eq:cubic_gen) and Δ_c = (R_vir/R_ta)⁻³ a_c³ Ω_m(z_c)/𝔛_ta³ (eq:delta_c_gen), the halo's mean
density over the *critical* density at z_c (``reference="mean"``: over the mean matter density
Ω_m(z_c) ρ_c(z_c)). For top-hats in Einstein–de Sitter Δ_c = 18π² ≈ 177.65.

The package wraps the Rust library ``deltac`` (the same code as the ``deltac`` command): its
cosmologies, profiles and shell settings are immutable values (equal, hashable, picklable),
every numeric argument broadcasts as NumPy does, and numbers are bit-identical to the CLI's.

>>> import numpy as np, deltac
>>> cosmo = deltac.Cosmology.wmap7()
>>> round(deltac.delta_c(deltac.Cosmology.eds(), 0.0, deltac.TopHat(), deltac.TopHatHalo()), 5)
177.65288
>>> round(deltac.delta_c(cosmo, 0.0, deltac.TopHat(), deltac.TopHatHalo()), 4)
97.9355
>>> deltac.delta_c(cosmo, np.array([0.0, 1.0]), deltac.PowerLaw(1.0), deltac.NFW([5.0, 10.0]))
array([24.76772365, 21.77084606])
>>> halo = deltac.realistic(deltac.Cosmology.planck18(), 1e15, 0.0)  # a 10¹⁵ M_⊙/h halo today
>>> bool(halo.inside_turnaround), round(halo.delta_c, 2), round(halo.concentration_200c, 2)
(True, 43.1, 3.77)

Calls that may take long (arrays, peaks, the shell code) release the GIL, run on
``threads=`` threads (default: every core, or ``RAYON_NUM_THREADS``) and stop on Ctrl-C
(``KeyboardInterrupt``; a shell simulation stops within one step). The package is fork-safe:
a forked child (``multiprocessing``) builds its own threads. Bad values raise ``ValueError``
naming the argument and element (``z_c[2] = -1: allowed z_c ≥ 0``), a collapse without an
answer :class:`CollapseError` (a ``ValueError``), a wrong type ``TypeError``.
"""

from __future__ import annotations

import json
import os
from typing import Any, Dict, List, Mapping, Optional, Union

from . import _core
from ._core import (
    NFW,
    Collapse,
    CollapseError,
    Cosmology,
    Einasto,
    FinalProfile,
    Halo,
    Hernquist,
    InitialProfile,
    Peak,
    PowerLaw,
    Shells,
    TableHalo,
    TableProfile,
    TopHat,
    TopHatHalo,
    bryan_norman,
    clear_cache,
    collapse,
    concentration,
    default_threads,
    delta_c,
    estimate_cost,
    growth,
    no_crossing_limit,
    realistic,
    seed,
    top_hat_delta_c,
    watson_rescaling,
)

__version__: str = _core.__version__

__all__ = [
    "Cosmology",
    "InitialProfile",
    "PowerLaw",
    "TopHat",
    "Peak",
    "TableProfile",
    "FinalProfile",
    "NFW",
    "Einasto",
    "Hernquist",
    "TopHatHalo",
    "TableHalo",
    "Shells",
    "Collapse",
    "Halo",
    "CollapseError",
    "delta_c",
    "collapse",
    "realistic",
    "estimate_cost",
    "concentration",
    "run",
    "top_hat_delta_c",
    "bryan_norman",
    "no_crossing_limit",
    "seed",
    "growth",
    "watson_rescaling",
    "default_threads",
    "clear_cache",
    "__version__",
]


def _rebuild(cls: Any, kwargs: Dict[str, Any]) -> Any:
    """Unpickles a value made with keyword arguments."""
    return cls(**kwargs)


def run(config: Union[str, "os.PathLike[str]", Mapping[str, Any]],
        out: Optional[Union[str, "os.PathLike[str]"]] = None) -> List[Dict[str, Any]]:
    """Runs a run file, as ``deltac run``: ``config`` is a path, or a dict with exactly the
    run-file schema (sections ``cosmology``, ``collapse``, ``initial``, ``final``, ``shells``,
    ``output``, ``sweep``; lists are sweeps; relative file names are taken from the file's
    directory, or from the current directory for a dict). Returns the points of
    ``results.json``: a list of dicts with its keys and values, bit-identical to the CLI's.
    With ``out``, also writes the run directory (``resolved.toml``, the point store
    ``points/``, ``results.csv``, ``results.parquet``, ``results.json``, the figure) as
    ``deltac run --out OUT`` does (``results.json`` whatever the run's size). Errors
    are the CLI's, naming run-file keys: ValueError (for a path, exactly what the CLI
    prints, file name first), OSError for files, TypeError for a ``config`` of another
    type."""
    if isinstance(config, Mapping):
        config = dict(config)
        base = os.getcwd()
    elif isinstance(config, (str, os.PathLike)):
        config = os.fspath(config)
        base = os.path.dirname(os.path.abspath(config))
    else:
        raise TypeError(f"config: expected a run-file path or a dict, got {type(config).__name__}")
    if out is None:
        return _core.records(config, base)
    directory = _core.run_dir(config, base, os.fspath(out))
    with open(os.path.join(directory, "results.json"), encoding="utf-8") as f:
        return json.load(f)["points"]
