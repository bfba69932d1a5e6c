"""Type stubs of deltac: the virialization overdensity Δ_c (see the module docstring)."""

import os
from typing import Any, Dict, List, Literal, Mapping, Optional, Tuple, Union, overload

import numpy as np
import numpy.typing as npt

__version__: str

_Array = npt.NDArray[np.float64]
_ArrayLike = npt.ArrayLike
_Method = Literal["auto", "energy", "analytic", "shells"]
_Seed = Literal["exact", "fit"]
_Reference = Literal["critical", "mean"]
_Path = Union[str, "os.PathLike[str]"]

class Cosmology:
    preset: str
    omega_m: float
    omega_lambda: float
    omega_k: float
    h: float
    omega_b: float
    sigma8: float
    n_s: float
    def __init__(
        self,
        omega_m: Optional[float] = ...,
        omega_lambda: Optional[float] = ...,
        h: Optional[float] = ...,
        omega_b: Optional[float] = ...,
        sigma8: Optional[float] = ...,
        n_s: Optional[float] = ...,
        *,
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

class _Initial: ...
class _Final: ...

class PowerLaw(_Initial):
    def __init__(self, beta: float, central_ratio: Union[float, Literal["max"]] = ...) -> None: ...

class TopHat(_Initial):
    def __init__(self) -> None: ...

class Peak(_Initial):
    def __init__(
        self,
        mass: float,
        smoothing_mass: Optional[float] = ...,
        smoothing_ratio: Optional[float] = ...,
        power_spectrum: str = ...,
        k_max: Optional[float] = ...,
        growth: Literal["carroll-press-turner", "exact"] = ...,
    ) -> None: ...

class TableProfile(_Initial):
    def __init__(self, x: _ArrayLike, shape: _ArrayLike) -> None: ...

class NFW(_Final):
    def __init__(self, concentration: float) -> None: ...

class Einasto(_Final):
    def __init__(self, alpha: float, concentration: float) -> None: ...

class Hernquist(_Final):
    def __init__(self, concentration: float) -> None: ...

class TopHatHalo(_Final):
    def __init__(self) -> None: ...

class TableHalo(_Final):
    def __init__(self, w: _ArrayLike, density: _ArrayLike) -> None: ...

_Value = Union[None, float, int, str]

class Collapse:
    # Outputs (None where a column does not apply).
    method: Optional[str]
    seed: Optional[float]
    x_ta: Optional[float]
    central_ratio_max: Optional[float]
    sigma0: Optional[float]
    gamma: Optional[float]
    r_star: Optional[float]
    smoothing_radius_mpc_h: Optional[float]
    lagrangian_radius_mpc_h: Optional[float]
    nu: Optional[float]
    theta: Optional[float]
    nu_threshold: Optional[float]
    nu_mean: Optional[float]
    nu_sigma: Optional[float]
    theta_mean: Optional[float]
    theta_sigma: Optional[float]
    zeta: Optional[float]
    u_ta: Optional[float]
    k_ta: Optional[float]
    u_ta_lambda: Optional[float]
    u_vir: Optional[float]
    u_vir_lambda: Optional[float]
    radius_ratio: Optional[float]
    delta_c: Optional[float]
    delta_c_mean: Optional[float]
    radius_ratio_top_hat: Optional[float]
    delta_c_top_hat: Optional[float]
    delta_c_bryan_norman: Optional[float]
    shells: Optional[int]
    shell_safety: Optional[float]
    steps: Optional[int]
    energy_error: Optional[float]
    crossings: Optional[int]
    reflections: Optional[int]
    shell_start: Optional[str]
    energy_ok: Optional[str]
    delta_c_error: Optional[float]
    delta_c_error_shells: Optional[float]
    delta_c_error_safety: Optional[float]
    delta_c_extrapolated: Optional[float]
    delta_c_mean_error: Optional[float]
    radius_ratio_error: Optional[float]
    u_ta_error: Optional[float]
    k_ta_error: Optional[float]
    u_ta_lambda_error: Optional[float]
    converged: Optional[str]
    refine_stop: Optional[str]
    seconds: Optional[float]
    # Inputs.
    preset: str
    omega_m: float
    omega_lambda: float
    omega_k: float
    h: float
    omega_b: float
    sigma8: float
    n_s: float
    z_c: float
    seed_method: str
    method_requested: str
    stage: str
    initial_profile: str
    beta: Optional[float]
    central_ratio: Optional[float]
    mass_msun_h: Optional[float]
    smoothing_mass_msun_h: Optional[float]
    smoothing_mass_ratio: Optional[float]
    power_spectrum: Optional[str]
    k_max_h_mpc: Optional[float]
    growth: Optional[str]
    initial_file: Optional[str]
    final_profile: Optional[str]
    concentration: Optional[float]
    alpha: Optional[float]
    final_file: Optional[str]
    shell_count: Optional[int]
    safety_dyn: Optional[float]
    safety_v: Optional[float]
    safety_a: Optional[float]
    inner_radius: Optional[float]
    softening: Optional[float]
    crossing_steps: Optional[float]
    epsilon: Optional[float]
    energy_tolerance: Optional[float]
    step_scheme: Optional[str]
    convergence: Optional[str]
    tolerance: Optional[float]
    max_shells: Optional[int]
    min_safety: Optional[float]
    def __init__(self, record: Mapping[str, _Value]) -> None: ...
    def as_dict(self) -> Dict[str, _Value]: ...

@overload
def delta_c(cosmology: Cosmology, z_c: float, initial: _Initial, final: _Final, *,
            method: _Method = ..., seed: _Seed = ..., reference: _Reference = ...,
            shells: Optional[Mapping[str, Any]] = ...) -> float: ...
@overload
def delta_c(cosmology: Cosmology, z_c: _ArrayLike, initial: _Initial, final: _Final, *,
            method: _Method = ..., seed: _Seed = ..., reference: _Reference = ...,
            shells: Optional[Mapping[str, Any]] = ...) -> Union[float, _Array]: ...
def collapse(cosmology: Cosmology, z_c: float, initial: _Initial, final: _Final, *,
             method: _Method = ..., seed: _Seed = ...,
             shells: Optional[Mapping[str, Any]] = ...) -> Collapse: ...
def run(config: Union[_Path, Mapping[str, Any]],
        out: Optional[_Path] = ...) -> List[Dict[str, _Value]]: ...
@overload
def top_hat_delta_c(cosmology: Cosmology, z: float) -> float: ...
@overload
def top_hat_delta_c(cosmology: Cosmology, z: _ArrayLike) -> Union[float, _Array]: ...
@overload
def bryan_norman(cosmology: Cosmology, z: float) -> float: ...
@overload
def bryan_norman(cosmology: Cosmology, z: _ArrayLike) -> Union[float, _Array]: ...
@overload
def no_crossing_limit(cosmology: Cosmology, z_c: float) -> float: ...
@overload
def no_crossing_limit(cosmology: Cosmology, z_c: _ArrayLike) -> Union[float, _Array]: ...
@overload
def seed(cosmology: Cosmology, z_c: float, method: _Seed = ...) -> float: ...
@overload
def seed(cosmology: Cosmology, z_c: _ArrayLike, method: _Seed = ...) -> Union[float, _Array]: ...
@overload
def growth(cosmology: Cosmology, z: float) -> float: ...
@overload
def growth(cosmology: Cosmology, z: _ArrayLike) -> Union[float, _Array]: ...
def watson_rescaling(cosmology: Cosmology, delta: _ArrayLike, sigma: _ArrayLike, z: _ArrayLike,
                     reference: _Reference = ...) -> Union[float, _Array]: ...
