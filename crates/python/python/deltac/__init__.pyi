"""Type stubs of deltac: the virialization overdensity Δ_c (see the module docstring).

A call is typed by its ``z_c`` (or ``z``, ``mass``): a float gives a float (or a result
whose columns are floats), an array gives an array. A profile holding arrays broadcasts
too; pass ``z_c`` as an array (``np.asarray``) for the array type in that case.
"""

import os
from typing import Any, Dict, Generic, List, Literal, Mapping, Optional, Tuple, TypeVar, Union, overload

import numpy as np
import numpy.typing as npt

__version__: str

_Array = npt.NDArray[np.float64]
_Numbers = Union[float, npt.ArrayLike]
_Method = Literal["auto", "energy", "analytic", "shells"]
_Seed = Literal["exact", "fit"]
_Reference = Literal["critical", "mean"]
_Stage = Literal["spectrum", "profile", "turnaround", "virial"]
_Path = Union[str, "os.PathLike[str]"]
_T = TypeVar("_T", float, _Array)

class CollapseError(ValueError): ...

class Cosmology:
    def __init__(
        self,
        omega_m: Optional[float] = ...,
        omega_lambda: Optional[float] = ...,
        h: Optional[float] = ...,
        omega_b: Optional[float] = ...,
        sigma8: Optional[float] = ...,
        n_s: Optional[float] = ...,
        preset: Literal["wmap7", "eds", "planck18"] = ...,
    ) -> None: ...
    @classmethod
    def eds(cls) -> Cosmology: ...
    @classmethod
    def wmap7(cls) -> Cosmology: ...
    @classmethod
    def planck18(cls) -> Cosmology: ...
    @classmethod
    def from_colossus(cls, c: Any) -> Cosmology: ...
    @classmethod
    def from_astropy(cls, cosmo: Any, sigma8: Optional[float] = ..., n_s: Optional[float] = ...) -> Cosmology: ...
    @property
    def preset(self) -> str: ...
    @property
    def omega_m(self) -> float: ...
    @property
    def omega_lambda(self) -> float: ...
    @property
    def omega_k(self) -> float: ...
    @property
    def h(self) -> float: ...
    @property
    def omega_b(self) -> float: ...
    @property
    def sigma8(self) -> float: ...
    @property
    def n_s(self) -> float: ...
    def __hash__(self) -> int: ...

class InitialProfile:
    @property
    def shape(self) -> List[int]: ...
    def __hash__(self) -> int: ...

class PowerLaw(InitialProfile):
    def __init__(self, beta: _Numbers, central_ratio: Union[_Numbers, Literal["max"]] = ...) -> None: ...
    @property
    def beta(self) -> Union[float, _Array]: ...
    @property
    def central_ratio(self) -> Union[float, _Array, str]: ...

class TopHat(InitialProfile):
    def __init__(self) -> None: ...

class Peak(InitialProfile):
    def __init__(
        self,
        mass: _Numbers,
        smoothing_mass: Optional[_Numbers] = ...,
        smoothing_ratio: Optional[_Numbers] = ...,
        power_spectrum: str = ...,
        k_max: Optional[_Numbers] = ...,
        growth: Literal["carroll-press-turner", "exact"] = ...,
    ) -> None: ...
    @property
    def mass(self) -> Union[float, _Array]: ...

class TableProfile(InitialProfile):
    def __init__(self, x: npt.ArrayLike, shape: npt.ArrayLike) -> None: ...

class FinalProfile:
    @property
    def shape(self) -> List[int]: ...
    def __hash__(self) -> int: ...

class NFW(FinalProfile):
    def __init__(self, concentration: Union[_Numbers, Literal["diemer19", "duffy08"]]) -> None: ...
    @property
    def concentration(self) -> Union[float, _Array, str]: ...

class Einasto(FinalProfile):
    def __init__(self, alpha: _Numbers, concentration: _Numbers) -> None: ...

class Hernquist(FinalProfile):
    def __init__(self, concentration: _Numbers) -> None: ...

class TopHatHalo(FinalProfile):
    def __init__(self) -> None: ...

class TableHalo(FinalProfile):
    def __init__(self, w: npt.ArrayLike, density: npt.ArrayLike) -> None: ...

class Shells:
    def __init__(
        self,
        *,
        count: Optional[int] = ...,
        safety: Optional[float] = ...,
        safety_dyn: Optional[float] = ...,
        safety_v: Optional[float] = ...,
        safety_a: Optional[float] = ...,
        inner_radius: Optional[float] = ...,
        softening: Optional[float] = ...,
        crossing_steps: Optional[float] = ...,
        epsilon: Optional[float] = ...,
        energy_tolerance: Optional[float] = ...,
        steps: Optional[Literal["global", "block"]] = ...,
        start: Optional[Literal["auto", "t0", "early"]] = ...,
    ) -> None: ...
    @classmethod
    def paper(cls) -> Shells: ...
    @property
    def count(self) -> int: ...

_ShellsArg = Optional[Union[Shells, Mapping[str, Any]]]

class _Result(Generic[_T]):
    columns: List[str]
    @property
    def stage(self) -> str: ...
    @property
    def shape(self) -> List[int]: ...
    def as_dict(self) -> Dict[str, Any]: ...
    def to_pandas(self) -> Any: ...
    def to_xarray(self) -> Any: ...

class Collapse(_Result[_T]):
    z_c: _T
    method: Any
    seed: Optional[_T]
    x_ta: Optional[_T]
    central_ratio_max: Optional[_T]
    zeta: Optional[_T]
    delta_c_top_hat: Optional[_T]
    radius_ratio_top_hat: Optional[_T]
    delta_c_bryan_norman: Optional[_T]
    central_ratio: Optional[_T]
    sigma0: Optional[_T]
    gamma: Optional[_T]
    r_star: Optional[_T]
    smoothing_radius_mpc_h: Optional[_T]
    nu: Optional[_T]
    theta: Optional[_T]
    lagrangian_radius_mpc_h: Optional[_T]
    u_ta: Optional[_T]
    k_ta: Optional[_T]
    u_ta_lambda: Optional[_T]
    binding: Optional[_T]
    u_vir: Optional[_T]
    u_vir_lambda: Optional[_T]
    radius_ratio: Optional[_T]
    delta_c: Optional[_T]
    delta_c_mean: Optional[_T]
    delta_c_identity: Optional[_T]
    delta_c_start: Optional[_T]
    delta_c_error: Optional[_T]
    delta_c_error_shells: Optional[_T]
    delta_c_error_safety: Optional[_T]
    delta_c_extrapolated: Optional[_T]
    binding_start: Optional[_T]
    halo_concentration: Optional[_T]
    concentration_200c: Optional[_T]
    mass_200c_msun_h: Optional[_T]
    inside_turnaround: Any
    mass_function_ratio: Optional[_T]
    mass_function_ratio_extrapolated: Optional[_T]
    shells: Any
    steps: Any
    energy_error: Optional[_T]
    energy_ok: Any
    crossings: Any
    reflections: Any
    shell_start: Any
    nu_threshold: Optional[_T]

class Halo(_Result[_T]):
    mass: _T
    z: _T
    delta_c: _T
    delta_c_mean: _T
    radius_ratio: _T
    concentration: _T
    concentration_200c: _T
    mass_200c_msun_h: _T
    nu: _T
    binding: _T
    inside_turnaround: Any

@overload
def delta_c(cosmology: Cosmology, z_c: float, initial: InitialProfile, final: FinalProfile, *,
            method: _Method = ..., seed: _Seed = ..., reference: _Reference = ...,
            shells: _ShellsArg = ..., threads: Optional[int] = ...,
            max_cost: Optional[float] = ...) -> float: ...
@overload
def delta_c(cosmology: Cosmology, z_c: npt.ArrayLike, initial: InitialProfile, final: FinalProfile, *,
            method: _Method = ..., seed: _Seed = ..., reference: _Reference = ...,
            shells: _ShellsArg = ..., threads: Optional[int] = ...,
            max_cost: Optional[float] = ...) -> _Array: ...
@overload
def collapse(cosmology: Cosmology, z_c: float, initial: InitialProfile,
             final: Optional[FinalProfile] = ..., *, method: _Method = ..., seed: _Seed = ...,
             stage: _Stage = ..., shells: _ShellsArg = ...,
             threads: Optional[int] = ..., max_cost: Optional[float] = ...) -> Collapse[float]: ...
@overload
def collapse(cosmology: Cosmology, z_c: npt.ArrayLike, initial: InitialProfile,
             final: Optional[FinalProfile] = ..., *, method: _Method = ..., seed: _Seed = ...,
             stage: _Stage = ..., shells: _ShellsArg = ...,
             threads: Optional[int] = ..., max_cost: Optional[float] = ...) -> Collapse[_Array]: ...
@overload
def realistic(cosmology: Cosmology, mass: float, z: float, *,
              concentration: Union[float, Literal["diemer19", "duffy08"]] = ...,
              smoothing_ratio: float = ..., seed: _Seed = ...,
              outside: Literal["nan", "raise", "keep"] = ...,
              threads: Optional[int] = ...) -> Halo[float]: ...
@overload
def realistic(cosmology: Cosmology, mass: npt.ArrayLike, z: _Numbers, *,
              concentration: Union[_Numbers, Literal["diemer19", "duffy08"]] = ...,
              smoothing_ratio: _Numbers = ..., seed: _Seed = ...,
              outside: Literal["nan", "raise", "keep"] = ...,
              threads: Optional[int] = ...) -> Halo[_Array]: ...
@overload
def concentration(cosmology: Cosmology, mass: float, z: float,
                  model: Literal["diemer19", "duffy08"] = ..., mdef: str = ...) -> float: ...
@overload
def concentration(cosmology: Cosmology, mass: npt.ArrayLike, z: _Numbers,
                  model: Literal["diemer19", "duffy08"] = ..., mdef: str = ...) -> _Array: ...
@overload
def top_hat_delta_c(cosmology: Cosmology, z: float) -> float: ...
@overload
def top_hat_delta_c(cosmology: Cosmology, z: npt.ArrayLike) -> _Array: ...
@overload
def bryan_norman(cosmology: Cosmology, z: float) -> float: ...
@overload
def bryan_norman(cosmology: Cosmology, z: npt.ArrayLike) -> _Array: ...
@overload
def no_crossing_limit(cosmology: Cosmology, z_c: float) -> float: ...
@overload
def no_crossing_limit(cosmology: Cosmology, z_c: npt.ArrayLike) -> _Array: ...
@overload
def seed(cosmology: Cosmology, z_c: float, method: _Seed = ...) -> float: ...
@overload
def seed(cosmology: Cosmology, z_c: npt.ArrayLike, method: _Seed = ...) -> _Array: ...
@overload
def growth(cosmology: Cosmology, z: float) -> float: ...
@overload
def growth(cosmology: Cosmology, z: npt.ArrayLike) -> _Array: ...
@overload
def watson_rescaling(cosmology: Cosmology, delta: float, sigma: float, z: float,
                     reference: _Reference = ...) -> float: ...
@overload
def watson_rescaling(cosmology: Cosmology, delta: _Numbers, sigma: _Numbers, z: _Numbers,
                     reference: _Reference = ...) -> _Array: ...
def estimate_cost(cosmology: Cosmology, z_c: _Numbers, initial: InitialProfile, *,
                  method: _Method = ..., seed: _Seed = ..., stage: Literal["turnaround", "virial"] = ...,
                  shells: _ShellsArg = ...) -> Tuple[float, int]: ...
def run(config: Union[_Path, Mapping[str, Any]],
        out: Optional[_Path] = ...) -> List[Dict[str, Any]]: ...
def default_threads() -> int: ...
def clear_cache() -> None: ...
