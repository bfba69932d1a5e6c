"""deltac: the virialization overdensity Δ_c of dark-matter halos under spherical collapse.

Rubin & Loeb, "The virialization density of peaks with general density profiles under
spherical collapse": a peak with an initial profile δ̄_i(x) turns around, then virializes
into a halo with profile ϱ(w). Energy conservation and the virial theorem give R_vir/R_ta
(eq:cubic_gen) and Δ_c = (R_vir/R_ta)⁻³ a_c³ Ω_m(z_c)/𝔛_ta³ (eq:delta_c_gen), the halo's mean
density over the *critical* density at z_c (``reference="mean"``: over the mean matter density
Ω_m(z_c) ρ_c(z_c)). For top-hats in Einstein–de Sitter Δ_c = 18π² ≈ 177.65.

This package is the Rust library ``deltac`` (the same code as the ``deltac`` command): every
call is validated and evaluated exactly as a run-file point of ``deltac run``, so numbers are
bit-identical to the CLI's ``results.json`` and bad input raises ``ValueError`` (``TypeError``
for a wrong type) with the CLI's one-line message naming the run-file key, its value and the
allowed range.

Example::

    import numpy as np, deltac
    cosmo = deltac.Cosmology.wmap7()
    peak = deltac.PowerLaw(beta=1.0, central_ratio=1.479)
    halo = deltac.NFW(concentration=5.0)
    deltac.delta_c(cosmo, 0.0, peak, halo)                 # float, relative to ρ_c(z_c)
    deltac.delta_c(cosmo, np.linspace(0, 3, 4), peak, halo, reference="mean")  # array
    deltac.collapse(cosmo, 0.0, peak, halo).radius_ratio   # R_vir/R_ta and every column

Computations release the GIL, run array work on all cores and stop on Ctrl-C
(``KeyboardInterrupt``; a shell simulation already running finishes in the background).
"""

from __future__ import annotations

import json
import numbers
import os
from typing import Any, Dict, List, Mapping, Optional, Tuple, Union

import numpy as np

from . import _core

__version__: str = _core.__version__

__all__ = [
    "Cosmology",
    "PowerLaw",
    "TopHat",
    "Peak",
    "TableProfile",
    "NFW",
    "Einasto",
    "Hernquist",
    "TopHatHalo",
    "TableHalo",
    "Collapse",
    "delta_c",
    "collapse",
    "run",
    "top_hat_delta_c",
    "bryan_norman",
    "no_crossing_limit",
    "seed",
    "growth",
    "watson_rescaling",
    "__version__",
]

def _number(name: str, value: Any) -> float:
    """`value` as a float, or TypeError naming `name` (bools and strings are not numbers)."""
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (numbers.Real, np.ndarray)):
        raise TypeError(f"{name}: expected a number, got {type(value).__name__} {value!r}")
    if isinstance(value, np.ndarray):
        if value.ndim != 0:
            raise TypeError(f"{name}: expected a number, got an array of shape {value.shape}")
        return _number(name, value.item())
    return float(value)


def _text(name: str, value: Any) -> str:
    if not isinstance(value, str):
        raise TypeError(f"{name}: expected a string, got {type(value).__name__} {value!r}")
    return value


def _column(name: str, values: Any) -> List[float]:
    """A 1-D float column for a table, or TypeError naming it."""
    try:
        a = np.asarray(values, dtype=float)
    except (TypeError, ValueError) as e:
        raise TypeError(f"{name}: expected a 1-D array of numbers ({e})") from None
    if a.ndim != 1:
        raise TypeError(f"{name}: expected a 1-D array of numbers, got shape {a.shape}")
    return a.tolist()


def _redshifts(name: str, z: Any) -> np.ndarray:
    """`z` as a float array (any shape), or TypeError naming it."""
    if isinstance(z, (bool, np.bool_, str, bytes)):
        raise TypeError(f"{name}: expected a number or an array of numbers, got {z!r}")
    try:
        return np.asarray(z, dtype=float)
    except (TypeError, ValueError) as e:
        raise TypeError(f"{name}: expected a number or an array of numbers ({e})") from None


class Cosmology:
    """A background cosmology: a preset and the parameters that override it.

    Parameters (all optional, defaults from ``preset``, as in a run file's ``[cosmology]``):
    ``omega_m`` Ω_m > 0, ``omega_lambda`` Ω_Λ (curvature Ω_k = 1 − Ω_m − Ω_Λ is allowed),
    ``h`` = H0/(100 km/s/Mpc) > 0, ``omega_b`` with 0 ≤ Ω_b < Ω_m (when only Ω_m is changed
    Ω_b keeps the preset's Ω_b/Ω_m), ``sigma8`` σ8 > 0, ``n_s``; ``preset`` is ``"wmap7"`` (the
    paper's (0.27, 0.73), default), ``"eds"`` or ``"planck18"``. Radiation is neglected.

    The resolved values are attributes: ``omega_m``, ``omega_lambda``, ``omega_k``, ``h``,
    ``omega_b``, ``sigma8``, ``n_s``, ``preset``.
    """

    __slots__ = ("_given", "preset", "omega_m", "omega_lambda", "omega_k", "h", "omega_b",
                 "sigma8", "n_s")

    def __init__(
        self,
        omega_m: Optional[float] = None,
        omega_lambda: Optional[float] = None,
        h: Optional[float] = None,
        omega_b: Optional[float] = None,
        sigma8: Optional[float] = None,
        n_s: Optional[float] = None,
        *,
        preset: str = "wmap7",
    ) -> None:
        given: Dict[str, Any] = {"preset": _text("preset", preset)}
        for key, v in (("omega_m", omega_m), ("omega_lambda", omega_lambda), ("h", h),
                       ("omega_b", omega_b), ("sigma8", sigma8), ("n_s", n_s)):
            if v is not None:
                given[key] = _number(key, v)
        self._given = given
        (inputs,) = _core.plan(
            {"cosmology": given, "collapse": {"stage": "profile"},
             "initial": {"profile": "top-hat"}},
            os.getcwd(),
        )
        self.preset = inputs["preset"]
        for key in ("omega_m", "omega_lambda", "omega_k", "h", "omega_b", "sigma8", "n_s"):
            object.__setattr__(self, key, inputs[key])

    @classmethod
    def eds(cls) -> "Cosmology":
        """Einstein–de Sitter, Ω_m = 1, Ω_Λ = 0 (Δ_c = 18π² for top-hats)."""
        return cls(preset="eds")

    @classmethod
    def wmap7(cls) -> "Cosmology":
        """WMAP7+BAO+H0, (Ω_m, Ω_Λ) = (0.27, 0.73): the paper's cosmology."""
        return cls(preset="wmap7")

    @classmethod
    def planck18(cls) -> "Cosmology":
        """Planck 2018."""
        return cls(preset="planck18")

    @classmethod
    def from_colossus(cls, c: Any) -> "Cosmology":
        """The cosmology of a Colossus ``Cosmology`` object (or anything with ``Om0``, ``Ode0``,
        ``H0`` in km/s/Mpc, ``Ob0``, ``sigma8``, ``ns``); Colossus is not needed."""
        return cls(omega_m=c.Om0, omega_lambda=c.Ode0, h=c.H0 / 100.0, omega_b=c.Ob0,
                   sigma8=c.sigma8, n_s=c.ns)

    def _params(self) -> Tuple[float, float, float, float, float, float]:
        return (self.omega_m, self.omega_lambda, self.h, self.omega_b, self.sigma8, self.n_s)

    def __repr__(self) -> str:
        return (f"Cosmology(omega_m={self.omega_m!r}, omega_lambda={self.omega_lambda!r}, "
                f"h={self.h!r}, omega_b={self.omega_b!r}, sigma8={self.sigma8!r}, "
                f"n_s={self.n_s!r}, preset={self.preset!r})")

    def __eq__(self, other: object) -> bool:
        return isinstance(other, Cosmology) and self._params() == other._params()

    def __hash__(self) -> int:
        return hash(self._params())


_DEFAULT: List[Cosmology] = []


def _default_cosmology() -> Cosmology:
    """The run files' default cosmology (wmap7), built once: profiles are validated in it."""
    if not _DEFAULT:
        _DEFAULT.append(Cosmology())
    return _DEFAULT[0]


class _Profile:
    """A profile: its run-file section, and a table where it carries one."""

    _section: Dict[str, Any]
    _table: Optional[Tuple[List[float], List[float]]] = None
    _slot = ""

    def __repr__(self) -> str:
        keys = ", ".join(f"{k}={v!r}" for k, v in self._section.items() if k != "profile")
        return f"{type(self).__name__}({keys})"

    def _check(self) -> None:
        """Validates the profile with the CLI's rules (raises ValueError)."""
        initial = self if isinstance(self, _Initial) else TopHat()
        final = self if isinstance(self, _Final) else TopHatHalo()
        _core.plan(*_config(_default_cosmology(), 0.0, initial, final, "analytic", "exact", None,
                            "virial"))


class _Initial(_Profile):
    _slot = "initial"


class _Final(_Profile):
    _slot = "final"


class PowerLaw(_Initial):
    """Initial profile δ̄_i(x)/δ̄_i(R_i) = 1 + (ratio − 1)(1 − x^β) (eq:initial_density_profile).

    ``beta`` β > 0; ``central_ratio`` δ̄_i(0)/δ̄_i(R_i) ≥ 1, or ``"max"`` (default) for the
    no-crossing limit at z_c (eq:t_ta_max), the most concentrated profile whose shells do
    not cross before turn-around.
    """

    def __init__(self, beta: float, central_ratio: Union[float, str] = "max") -> None:
        # A string other than "max" is refused by the run-file reader, with its message.
        ratio: Any = central_ratio if isinstance(central_ratio, str) else _number(
            "central_ratio", central_ratio)
        self._section = {"profile": "power-law", "beta": _number("beta", beta),
                         "central_ratio": ratio}
        self._check()


class TopHat(_Initial):
    """A uniform initial sphere (δ̄_i constant inside R_i)."""

    def __init__(self) -> None:
        self._section = {"profile": "top-hat"}


class Peak(_Initial):
    """The average profile of a BBKS peak of the Gaussian random field (App. B).

    ``mass`` M in M_⊙/h; the smoothing scale as ``smoothing_mass`` M_f in M_⊙/h or
    ``smoothing_ratio`` M_f/M in [1e-10, 1) (exactly one); ``power_spectrum`` one of
    ``"eisenstein-hu"`` (default), ``"eisenstein-hu-no-wiggle"``, ``"bbks"`` or a file
    (k [h/Mpc], P [(Mpc/h)³]) renormalised to σ8; ``k_max`` the upper end of the k integrals
    in h/Mpc (default: the spectrum's range); ``growth`` the growth factor of the ν solve,
    ``"carroll-press-turner"`` (the paper's) or ``"exact"``. Results carry ν and θ.
    """

    def __init__(
        self,
        mass: float,
        smoothing_mass: Optional[float] = None,
        smoothing_ratio: Optional[float] = None,
        power_spectrum: str = "eisenstein-hu",
        k_max: Optional[float] = None,
        growth: str = "carroll-press-turner",
    ) -> None:
        opt = lambda name, v: None if v is None else _number(name, v)  # noqa: E731
        self._section = {
            "profile": "peak",
            "mass_msun_h": _number("mass", mass),
            "smoothing_mass_msun_h": opt("smoothing_mass", smoothing_mass),
            "smoothing_mass_ratio": opt("smoothing_ratio", smoothing_ratio),
            "power_spectrum": _text("power_spectrum", power_spectrum),
            "k_max_h_mpc": opt("k_max", k_max),
            "growth": _text("growth", growth),
        }
        self._check()


class TableProfile(_Initial):
    """A tabulated initial profile: ``x`` = r/R_i from 0 to 1 and ``shape`` = δ̄_i(x)
    (normalised to δ̄_i(1) = 1), monotone cubic interpolation between points."""

    def __init__(self, x: Any, shape: Any) -> None:
        self._section = {"profile": "top-hat"}  # the placeholder the table replaces
        self._table = (_column("x", x), _column("shape", shape))
        self._check()

    def __repr__(self) -> str:
        return f"TableProfile({len(self._table[0])} points)"


class NFW(_Final):
    """Navarro–Frenk–White halo ϱ ∝ 1/[cw(1 + cw)²] with concentration 0 < c ≤ 100
    (eq:u_vir_nfw)."""

    def __init__(self, concentration: float) -> None:
        self._section = {"profile": "nfw",
                         "concentration": _number("concentration", concentration)}
        self._check()


class Einasto(_Final):
    """Einasto halo ϱ ∝ exp[−(2/α)((cw)^α − 1)], shape 0.05 ≤ α ≤ 1, concentration 0 < c ≤ 100."""

    def __init__(self, alpha: float, concentration: float) -> None:
        self._section = {"profile": "einasto", "alpha": _number("alpha", alpha),
                         "concentration": _number("concentration", concentration)}
        self._check()


class Hernquist(_Final):
    """Hernquist halo ϱ ∝ 1/[cw(1 + cw)³] with concentration 0 < c ≤ 100."""

    def __init__(self, concentration: float) -> None:
        self._section = {"profile": "hernquist",
                         "concentration": _number("concentration", concentration)}
        self._check()


class TopHatHalo(_Final):
    """A uniform virialized sphere (𝒰_vir = 𝒰_vir^Λ = 1): the textbook Δ_c."""

    def __init__(self) -> None:
        self._section = {"profile": "top-hat"}


class TableHalo(_Final):
    """A tabulated virialized profile: ``w`` = r/R_vir in (0, 1] and ``density`` ϱ(w)."""

    def __init__(self, w: Any, density: Any) -> None:
        self._section = {"profile": "top-hat"}  # the placeholder the table replaces
        self._table = (_column("w", w), _column("density", density))
        self._check()

    def __repr__(self) -> str:
        return f"TableHalo({len(self._table[0])} points)"


def _config(cosmology: Cosmology, z_c: Any, initial: Any, final: Any, method: Any, seed: Any,
            shells: Any, stage: str) -> Tuple[Dict[str, Any], str, Any, Any]:
    """The run-file table of a call and the arguments of `_core.plan`/`_core.records`."""
    if not isinstance(cosmology, Cosmology):
        raise TypeError(f"cosmology: expected a deltac.Cosmology, got {type(cosmology).__name__}")
    if not isinstance(initial, _Initial):
        raise TypeError("initial: expected an initial profile (PowerLaw, TopHat, Peak, "
                        f"TableProfile), got {type(initial).__name__}")
    if final is not None and not isinstance(final, _Final):
        raise TypeError("final: expected a final profile (NFW, Einasto, Hernquist, "
                        f"TopHatHalo, TableHalo), got {type(final).__name__}")
    if shells is not None and not isinstance(shells, Mapping):
        raise TypeError(f"shells: expected a dict of [shells] keys, got {type(shells).__name__}")
    table: Dict[str, Any] = {
        "cosmology": dict(cosmology._given),
        "collapse": {"z_c": z_c, "seed": _text("seed", seed), "method": _text("method", method),
                     "stage": stage},
        "initial": dict(initial._section),
    }
    if final is not None:
        table["final"] = dict(final._section)
    if shells:
        table["shells"] = dict(shells)
    return table, os.getcwd(), initial._table, None if final is None else final._table


def _records(cosmology: Cosmology, z: np.ndarray, initial: Any, final: Any, method: str,
             seed: str, shells: Any, stage: str) -> Tuple[List[Dict[str, Any]], np.ndarray]:
    """The records of every distinct z_c of `z`, and for each element of `z` its record."""
    unique, inverse = np.unique(z.ravel(), return_inverse=True)
    if unique.size == 0:
        return [], inverse.reshape(z.shape)
    z_c: Any = unique.tolist() if unique.size > 1 else float(unique[0])
    recs = _core.records(*_config(cosmology, z_c, initial, final, method, seed, shells, stage))
    return recs, inverse.reshape(z.shape)


def _values(recs: List[Dict[str, Any]], index: np.ndarray, column: str, scalar: bool,
            what: str) -> Union[float, np.ndarray]:
    col = [r[column] for r in recs]
    missing = [r["z_c"] for r in recs if r[column] is None]
    if missing:
        raise ValueError(f"{what}: not defined at z_c = {missing[0]} in this cosmology")
    out = np.asarray(col, dtype=float)[index] if col else np.zeros(index.shape)
    return float(out) if scalar else out


def _reference(reference: Any) -> str:
    if _text("reference", reference) not in ("critical", "mean"):
        raise ValueError(f'reference = "{reference}": allowed "critical" or "mean"')
    return reference


def delta_c(
    cosmology: Cosmology,
    z_c: Any,
    initial: Any,
    final: Any,
    *,
    method: str = "auto",
    seed: str = "exact",
    reference: str = "critical",
    shells: Optional[Mapping[str, Any]] = None,
) -> Union[float, np.ndarray]:
    """Δ_c of a halo that collapses at redshift z_c (eq:delta_c_gen).

    Δ_c = ρ̄_halo/ρ_c(z_c): the mean density inside R_vir over the *critical* density at z_c
    (``reference="critical"``, the paper's convention), or over the mean matter density
    Ω_m(z_c) ρ_c(z_c) (``reference="mean"``, Δ_c/Ω_m(z_c)). Dimensionless.

    cosmology: a :class:`Cosmology`. z_c: collapse redshift z_c ≥ 0, a number (returns a
    float) or an array of any shape (returns an array of that shape; every element is
    evaluated on all cores, each distinct z_c once). initial: :class:`PowerLaw`,
    :class:`TopHat`, :class:`Peak` or :class:`TableProfile`. final: :class:`NFW`,
    :class:`Einasto`, :class:`Hernquist`, :class:`TopHatHalo` or :class:`TableHalo`.
    method: ``"auto"`` (the default) and ``"energy"`` give Δ_c from the energy identity, exact
    for every profile: the total turn-around energy B = 𝔛_ta[(5/3) m₄ δ̄_i(R_i)/a_i − Ω_k/Ω_m]
    with m₄ = 5∫₀¹ x⁴ δ̄_i(x)/δ̄_i(R_i) dx is conserved through shell crossing (``binding``
    column); ``"auto"`` also splits B into 𝒰_ta, 𝒦_ta by the analytic mapping where no shell
    crosses before turn-around (central ratio ≤ the no-crossing limit eq:t_ta_max).
    ``"analytic"`` (the mapping alone) and ``"shells"`` (the shell code of App. C, the
    identity's check; ``delta_c_identity`` beside it) take Δ_c from their own energies. seed: ``"exact"`` δ̄_i(R_i)/a_i from the exact
    collapse time, or ``"fit"`` (eq:fitting_di_ai). shells: a dict of the run file's
    ``[shells]`` keys (``count``, ``safety``, ``safety_dyn``, ``safety_v``, ``safety_a``,
    ``inner_radius``, ``softening``, ``crossing_steps``, ``epsilon``, ``energy_tolerance``,
    ``steps``); defaults are the paper's.

    Raises ValueError with the CLI's message (``initial.beta = -1: allowed β > 0``) for a
    value out of range or a collapse that fails, TypeError for an argument of the wrong type.
    Bit-identical to ``delta_c`` of the same point in ``deltac run``'s results.json.

    The top-hat in Einstein–de Sitter is 18π² (eq:delta_c) to the quadrature's rounding:

    >>> round(deltac.delta_c(deltac.Cosmology.eds(), 0.0, deltac.TopHat(), deltac.TopHatHalo()), 9)
    177.65287922
    """
    column = "delta_c" if _reference(reference) == "critical" else "delta_c_mean"
    z = _redshifts("z_c", z_c)
    recs, index = _records(cosmology, z, initial, final, method, seed, shells, "virial")
    return _values(recs, index, column, z.ndim == 0, "delta_c")


class Collapse:
    """Every column of a run-file point (``results.json``), as attributes; ``None`` where a
    column does not apply. Outputs include ``method`` (the solver used), ``seed``, ``x_ta``
    (𝔛_ta), ``central_ratio_max``, ``zeta`` (ζ), ``u_ta``, ``k_ta``, ``u_ta_lambda``
    (𝒰_ta, 𝒦_ta, 𝒰_ta^Λ), ``binding`` (B = 𝒰_ta − 𝒦_ta + ζ𝒰_ta^Λ, the total turn-around
    energy Δ_c uses), ``delta_c_identity`` (Δ_c of the energy identity beside a solver's own),
    ``u_vir``, ``u_vir_lambda``, ``radius_ratio`` (R_vir/R_ta),
    ``delta_c`` (over ρ_c), ``delta_c_mean`` (over ρ̄_m), ``delta_c_top_hat``,
    ``delta_c_bryan_norman``, peak quantities ``nu``, ``theta``, ``sigma0``, ``gamma``,
    ``r_star``, ``smoothing_radius_mpc_h``, ``lagrangian_radius_mpc_h`` and the shell code's
    ``shells``, ``steps``, ``energy_error``, ``crossings``, ``reflections``, ``shell_start``,
    ``energy_ok``, with the convergence estimate of a shell point (``delta_c_error``,
    ``delta_c_extrapolated``, ``converged``, …, see the README); the inputs (``omega_m``, ``z_c``, ``beta``, …) too. ``as_dict()`` gives them
    all in results.json's order."""

    __slots__ = ("_record",)

    def __init__(self, record: Mapping[str, Any]) -> None:
        object.__setattr__(self, "_record", dict(record))

    def __getattr__(self, name: str) -> Any:
        try:
            return self._record[name]
        except KeyError:
            raise AttributeError(f"Collapse has no column {name!r}") from None

    def __setattr__(self, name: str, value: Any) -> None:
        raise AttributeError("Collapse results are read-only")

    def __dir__(self) -> List[str]:
        return sorted(set(self._record) | {"as_dict"})

    def as_dict(self) -> Dict[str, Any]:
        """Every column, in results.json's order."""
        return dict(self._record)

    def __repr__(self) -> str:
        r = self._record
        return (f"Collapse(z_c={r['z_c']!r}, method={r['method']!r}, "
                f"radius_ratio={r['radius_ratio']!r}, delta_c={r['delta_c']!r})")


def collapse(
    cosmology: Cosmology,
    z_c: float,
    initial: Any,
    final: Any,
    *,
    method: str = "auto",
    seed: str = "exact",
    shells: Optional[Mapping[str, Any]] = None,
) -> Collapse:
    """Every output of one collapse at a scalar z_c ≥ 0 (arguments as :func:`delta_c`): a
    :class:`Collapse` with the columns of the run-file point, bit-identical to
    ``deltac run``'s results.json."""
    z = _number("z_c", z_c)
    recs, _ = _records(cosmology, np.asarray(z), initial, final, method, seed, shells,
                       "virial")
    return Collapse(recs[0])


def run(config: Union[str, "os.PathLike[str]", Mapping[str, Any]],
        out: Optional[Union[str, "os.PathLike[str]"]] = None) -> List[Dict[str, Any]]:
    """Runs a run file, as ``deltac run``: ``config`` is a path, or a dict with exactly the
    run-file schema (sections ``cosmology``, ``collapse``, ``initial``, ``final``, ``shells``,
    ``output``, ``sweep``; lists are sweeps; relative file names are taken from the file's
    directory, or from the current directory for a dict). Returns the points of
    ``results.json``: a list of dicts with its keys and values. With ``out``, also writes the
    run directory (``resolved.toml``, ``points/``, ``results.json``, ``results.csv``, the
    figure) as ``deltac run --out OUT`` does. Errors: ValueError/TypeError with the CLI's
    message (for a path, exactly what the CLI prints, file name first); OSError for files."""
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


def _context_column(cosmology: Cosmology, z: Any, column: str, seed_method: str,
                    what: str) -> Union[float, np.ndarray]:
    """A column of the collapse context (seed, top-hat values, no-crossing limit) over z_c."""
    zs = _redshifts("z_c", z)
    recs, index = _records(cosmology, zs, TopHat(), None, "analytic", seed_method, None,
                           "profile")
    return _values(recs, index, column, zs.ndim == 0, what)


def top_hat_delta_c(cosmology: Cosmology, z: Any) -> Union[float, np.ndarray]:
    """The textbook top-hat Δ_c(z) over the critical density, exact (no fit): the exact seed,
    (𝒰_ta, 𝒦_ta, 𝒰_ta^Λ) = (1, 0, 1) and (𝒰_vir, 𝒰_vir^Λ) = (1, 1) in eq:cubic_gen and
    eq:delta_c_gen; 18π² in E-dS. ``z`` ≥ 0, number or array."""
    return _context_column(cosmology, z, "delta_c_top_hat", "exact", "top_hat_delta_c")


def bryan_norman(cosmology: Cosmology, z: Any) -> Union[float, np.ndarray]:
    """Bryan & Norman's (1998) fit to the top-hat Δ_c over the critical density,
    18π² + 82x − 39x² (flat) or 18π² + 60x − 32x² (Ω_Λ = 0), x = Ω_m(z) − 1; ValueError in
    other cosmologies. ``z`` ≥ 0, number or array."""
    return _context_column(cosmology, z, "delta_c_bryan_norman", "exact", "bryan_norman")


def no_crossing_limit(cosmology: Cosmology, z_c: Any) -> Union[float, np.ndarray]:
    """(δ̄_i(0)/δ̄_i(R_i))_max (eq:t_ta_max): the largest central ratio whose shells do not
    cross before turn-around at z_c (the analytic mapping's range; ``method="auto"`` uses it).
    Dimensionless; ``z_c`` ≥ 0, number or array."""
    return _context_column(cosmology, z_c, "central_ratio_max", "exact", "no_crossing_limit")


def seed(cosmology: Cosmology, z_c: Any, method: str = "exact") -> Union[float, np.ndarray]:
    """The seed δ̄_i(R_i)/a_i of a top-hat that collapses at z_c (linear, extrapolated to
    a → 0, dimensionless): ``method="exact"`` from the exact collapse time, ``"fit"`` the
    paper's fit (eq:fitting_di_ai). ``z_c`` ≥ 0, number or array."""
    return _context_column(cosmology, z_c, "seed", method, "seed")


def growth(cosmology: Cosmology, z: Any) -> Union[float, np.ndarray]:
    """The exact linear growth factor D(z) = (5Ω_m/2) E(a) ∫_0^a da'/(a'E(a'))³ (Heath 1977),
    normalised D → a as a → 0 (D = a = 1/(1+z) in E-dS). ``z`` > −1, number or array."""
    zs = _redshifts("z", z)
    out = np.asarray(_core.growth(cosmology._params(), zs.ravel().tolist()), dtype=float)
    return float(out[0]) if zs.ndim == 0 else out.reshape(zs.shape)


def watson_rescaling(cosmology: Cosmology, delta: Any, sigma: Any, z: Any,
                     reference: str = "critical") -> Union[float, np.ndarray]:
    """Γ = f_Δ/f_178 (Watson et al. 2013, MNRAS 433, 1230, eqs. 13–15): the SO mass function
    at overdensity Δ over that at Δ = 178 times the mean density,
    Γ = C(Δ)(Δ'/178)^d(z) exp[p(1 − Δ'/178)/σ^q], Δ' = Δ over the mean matter density,
    C = exp[0.023(Δ'/178 − 1)], d = −0.456 Ω_m(z) − 0.139, p = 0.072, q = 2.130 (the paper's
    fig:mass_func). ``delta`` Δ > 0 over the ``reference`` density (``"critical"`` or
    ``"mean"``), ``sigma`` σ(M, z) > 0, ``z`` > −1; numbers or arrays, broadcast."""
    mean = _reference(reference) == "mean"
    d, s, zz = np.broadcast_arrays(_redshifts("delta", delta), _redshifts("sigma", sigma),
                                   _redshifts("z", z))
    out = np.asarray(_core.watson_rescaling(cosmology._params(), d.ravel().tolist(),
                                            s.ravel().tolist(), zz.ravel().tolist(), mean),
                     dtype=float)
    return float(out[0]) if d.ndim == 0 else out.reshape(d.shape)
