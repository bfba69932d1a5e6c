//! The helpers that are not columns of a run-file point: the linear growth factor and
//! Watson et al.'s mass-function rescaling, element-wise over arrays on all cores.

use pyo3::prelude::*;
use rayon::prelude::*;

use cosmo::{Cosmology, CosmologyParams};
use deltac::Shortest;
use virial::Overdensity;

use crate::errors::{Failure, Messages};

/// (Ω_m, Ω_Λ, h, Ω_b, σ8, n_s) of a resolved `deltac.Cosmology`.
type Params = (f64, f64, f64, f64, f64, f64);

fn cosmology(p: Params) -> Result<Cosmology, Failure> {
    let (omega_m, omega_lambda, h, omega_b, sigma8, n_s) = p;
    Cosmology::new(CosmologyParams {
        omega_m,
        omega_lambda,
        h,
        omega_b,
        sigma8,
        n_s,
    })
    .map_err(|e| Failure::Value(format!("cosmology: {}", e.to_string().replace('\n', " "))))
}

/// Element-wise `f` over `xs` on rayon's pool with the GIL released; the first error wins.
fn map_all<F>(py: Python<'_>, xs: Vec<f64>, f: F) -> PyResult<Vec<f64>>
where
    F: Fn(usize, f64) -> Result<f64, Failure> + Send + Sync + 'static,
{
    crate::worker::run(py, Messages::Python, move |_cancel| {
        xs.par_iter().enumerate().map(|(i, &x)| f(i, x)).collect()
    })
}

/// D(z), the exact linear growth factor normalised D → a as a → 0 (cosmo's Heath integral).
#[pyfunction]
pub(crate) fn growth(py: Python<'_>, params: Params, z: Vec<f64>) -> PyResult<Vec<f64>> {
    let c = cosmology(params).map_err(|e| e.to_py(Messages::Python))?;
    map_all(py, z, move |_, z| {
        if !(z.is_finite() && z > -1.0) {
            return Err(Failure::Value(format!(
                "z = {}: allowed −1 < z < ∞",
                Shortest(z)
            )));
        }
        c.growth(1.0 / (1.0 + z))
            .map_err(|e| Failure::Value(format!("growth (z = {}): {e}", Shortest(z))))
    })
}

/// Γ = f_Δ/f_178 of Watson et al. (2013) for Δ against `reference` (`critical` or `mean`).
#[pyfunction]
pub(crate) fn watson_rescaling(
    py: Python<'_>,
    params: Params,
    delta: Vec<f64>,
    sigma: Vec<f64>,
    z: Vec<f64>,
    mean: bool,
) -> PyResult<Vec<f64>> {
    let c = cosmology(params).map_err(|e| e.to_py(Messages::Python))?;
    map_all(py, z, move |i, z| {
        if !(z.is_finite() && z > -1.0) {
            return Err(Failure::Value(format!(
                "z = {}: allowed −1 < z < ∞",
                Shortest(z)
            )));
        }
        let d = if mean {
            Overdensity::Mean(delta[i])
        } else {
            Overdensity::Critical(delta[i])
        };
        virial::watson_rescaling(&c, d, sigma[i], z)
            .map_err(|e| Failure::Value(e.to_string().replace('\n', " ")))
    })
}
