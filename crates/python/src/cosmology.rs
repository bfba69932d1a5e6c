//! `deltac.Cosmology`: an immutable background, the library's `Cosmology` with the preset it
//! started from.

use std::hash::{Hash, Hasher};

use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyType;

use deltac::{CosmologyOverrides, Preset};

use crate::errors::{argument, library_error};
use crate::helpers::number;

/// A background cosmology: a preset and the parameters that override it (all optional).
///
/// ``omega_m`` Ω_m (0 < Ω_m ≤ 10), ``omega_lambda`` Ω_Λ (0 ≤ Ω_Λ ≤ 10; curvature
/// Ω_k = 1 − Ω_m − Ω_Λ is allowed), ``h`` = H₀/(100 km/s/Mpc) (0.1 ≤ h ≤ 2), ``omega_b``
/// Ω_b (0 ≤ Ω_b < Ω_m; when only Ω_m is changed Ω_b keeps the preset's Ω_b/Ω_m), ``sigma8``
/// σ8 (the rms of the linear density in 8 Mpc/h spheres today, 0 < σ8 ≤ 5), ``n_s`` the
/// primordial spectral index; ``preset`` is ``"wmap7"`` (the paper's (0.27, 0.73),
/// default), ``"eds"`` or ``"planck18"``. Radiation is neglected.
///
/// Immutable, compared and hashed by value, picklable. The resolved parameters are
/// attributes; ``omega_k`` is 1 − Ω_m − Ω_Λ.
#[pyclass(frozen, module = "deltac", name = "Cosmology")]
#[derive(Debug, Clone)]
pub(crate) struct PyCosmology {
    pub(crate) preset: Preset,
    pub(crate) inner: deltac::Cosmology,
}

/// A preset's name.
fn preset_name(p: Preset) -> &'static str {
    match p {
        Preset::Eds => "eds",
        Preset::Wmap7 => "wmap7",
        Preset::Planck18 => "planck18",
    }
}

impl PyCosmology {
    /// The cosmology of `preset` with `overrides`.
    pub(crate) fn build(preset: Preset, overrides: &CosmologyOverrides) -> PyResult<Self> {
        let params = preset.with(overrides).map_err(|e| library_error(e, ""))?;
        let inner = deltac::Cosmology::new(params).map_err(|e| {
            PyValueError::new_err(format!(
                "{} = {}, {} = {}: {}",
                argument(deltac::Field::Cosmology("omega_m")),
                deltac::Shortest(params.omega_m),
                argument(deltac::Field::Cosmology("omega_lambda")),
                deltac::Shortest(params.omega_lambda),
                e.to_string().replace('\n', " ")
            ))
        })?;
        Ok(PyCosmology { preset, inner })
    }

    /// The six parameters' bits.
    fn bits(&self) -> [u64; 6] {
        let p = self.inner.params();
        [p.omega_m, p.omega_lambda, p.h, p.omega_b, p.sigma8, p.n_s].map(f64::to_bits)
    }
}

#[pymethods]
impl PyCosmology {
    #[new]
    #[pyo3(signature = (omega_m=None, omega_lambda=None, h=None, omega_b=None, sigma8=None, n_s=None, preset=None))]
    fn py_new(
        omega_m: Option<&Bound<'_, PyAny>>,
        omega_lambda: Option<&Bound<'_, PyAny>>,
        h: Option<&Bound<'_, PyAny>>,
        omega_b: Option<&Bound<'_, PyAny>>,
        sigma8: Option<&Bound<'_, PyAny>>,
        n_s: Option<&Bound<'_, PyAny>>,
        preset: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        let opt = |name: &str, v: Option<&Bound<'_, PyAny>>| -> PyResult<Option<f64>> {
            match v {
                Some(v) if !v.is_none() => number(name, v).map(Some),
                _ => Ok(None),
            }
        };
        let preset_text = match preset {
            Some(p) if !p.is_none() => crate::helpers::text("preset", p)?,
            _ => "wmap7".to_string(),
        };
        let preset = match preset_text.as_str() {
            "eds" => Preset::Eds,
            "wmap7" => Preset::Wmap7,
            "planck18" => Preset::Planck18,
            other => {
                return Err(PyValueError::new_err(format!(
                    "preset = \"{other}\": one of \"wmap7\", \"eds\", \"planck18\""
                )));
            }
        };
        let overrides = CosmologyOverrides {
            omega_m: opt("omega_m", omega_m)?,
            omega_lambda: opt("omega_lambda", omega_lambda)?,
            h: opt("h", h)?,
            omega_b: opt("omega_b", omega_b)?,
            sigma8: opt("sigma8", sigma8)?,
            n_s: opt("n_s", n_s)?,
        };
        PyCosmology::build(preset, &overrides)
    }

    /// Einstein–de Sitter, Ω_m = 1, Ω_Λ = 0 (Δ_c = 18π² for top-hats).
    #[classmethod]
    fn eds(_cls: &Bound<'_, PyType>) -> Self {
        PyCosmology {
            preset: Preset::Eds,
            inner: Preset::Eds.cosmology(),
        }
    }

    /// WMAP7+BAO+H₀, (Ω_m, Ω_Λ) = (0.27, 0.73): the paper's cosmology.
    #[classmethod]
    fn wmap7(_cls: &Bound<'_, PyType>) -> Self {
        PyCosmology {
            preset: Preset::Wmap7,
            inner: Preset::Wmap7.cosmology(),
        }
    }

    /// Planck 2018.
    #[classmethod]
    fn planck18(_cls: &Bound<'_, PyType>) -> Self {
        PyCosmology {
            preset: Preset::Planck18,
            inner: Preset::Planck18.cosmology(),
        }
    }

    /// The cosmology of a Colossus ``Cosmology`` (or anything with ``Om0``, ``Ode0``, ``H0``
    /// in km/s/Mpc, ``Ob0``, ``sigma8``, ``ns``); Colossus itself is not needed.
    #[classmethod]
    fn from_colossus(_cls: &Bound<'_, PyType>, c: &Bound<'_, PyAny>) -> PyResult<Self> {
        let get = |attr: &str| -> PyResult<f64> { number(attr, &c.getattr(attr)?) };
        PyCosmology::build(
            Preset::Wmap7,
            &CosmologyOverrides {
                omega_m: Some(get("Om0")?),
                omega_lambda: Some(get("Ode0")?),
                h: Some(get("H0")? / 100.0),
                omega_b: Some(get("Ob0")?),
                sigma8: Some(get("sigma8")?),
                n_s: Some(get("ns")?),
            },
        )
    }

    /// The cosmology of an astropy ``FLRW`` cosmology (``astropy.cosmology.Planck18``), with
    /// ``sigma8`` and ``n_s``, which astropy does not carry (defaults: Planck 2018's 0.8102
    /// and 0.9665). H₀, Ω_b and the curvature ``Ok0`` are astropy's. deltac has no radiation
    /// and no neutrino species: Ω_m = ``Om0`` + ``Onu0`` (astropy's ``Om0`` leaves neutrinos
    /// out; massive ones are matter at the redshifts of halo collapse, and Planck's Ω_m
    /// counts them), and Ω_Λ = 1 − Ω_m − Ω_k, so a flat astropy cosmology stays flat (its
    /// photons' 5·10⁻⁵ go to Λ). Planck18 becomes the ``planck18`` preset to 10⁻⁴.
    #[classmethod]
    #[pyo3(signature = (cosmo, sigma8=None, n_s=None))]
    fn from_astropy(
        _cls: &Bound<'_, PyType>,
        cosmo: &Bound<'_, PyAny>,
        sigma8: Option<&Bound<'_, PyAny>>,
        n_s: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        let get = |attr: &str| -> PyResult<f64> { number(attr, &cosmo.getattr(attr)?) };
        let h0 = cosmo.getattr("H0")?;
        // An astropy Quantity in km/s/Mpc: its value.
        let h0 = match h0.getattr("value") {
            Ok(v) => number("H0", &v)?,
            Err(_) => number("H0", &h0)?,
        };
        let planck = Preset::Planck18.params();
        let given = |name: &str, v: Option<&Bound<'_, PyAny>>, default: f64| match v {
            Some(v) if !v.is_none() => number(name, v),
            _ => Ok(default),
        };
        let omega_b = match cosmo.getattr("Ob0") {
            Ok(v) if !v.is_none() => number("Ob0", &v)?,
            _ => 0.0,
        };
        let neutrinos = match cosmo.getattr("Onu0") {
            Ok(v) if !v.is_none() => number("Onu0", &v)?,
            _ => 0.0,
        };
        let omega_m = get("Om0")? + neutrinos;
        PyCosmology::build(
            Preset::Planck18,
            &CosmologyOverrides {
                omega_m: Some(omega_m),
                omega_lambda: Some(1.0 - omega_m - get("Ok0")?),
                h: Some(h0 / 100.0),
                omega_b: Some(omega_b),
                sigma8: Some(given("sigma8", sigma8, planck.sigma8)?),
                n_s: Some(given("n_s", n_s, planck.n_s)?),
            },
        )
    }

    /// The preset the parameters started from.
    #[getter]
    fn preset(&self) -> &'static str {
        preset_name(self.preset)
    }
    /// Ω_m.
    #[getter]
    fn omega_m(&self) -> f64 {
        self.inner.params().omega_m
    }
    /// Ω_Λ.
    #[getter]
    fn omega_lambda(&self) -> f64 {
        self.inner.params().omega_lambda
    }
    /// Ω_k = 1 − Ω_m − Ω_Λ.
    #[getter]
    fn omega_k(&self) -> f64 {
        self.inner.omega_k()
    }
    /// h = H₀/(100 km/s/Mpc).
    #[getter]
    fn h(&self) -> f64 {
        self.inner.params().h
    }
    /// Ω_b.
    #[getter]
    fn omega_b(&self) -> f64 {
        self.inner.params().omega_b
    }
    /// σ8.
    #[getter]
    fn sigma8(&self) -> f64 {
        self.inner.params().sigma8
    }
    /// n_s.
    #[getter]
    fn n_s(&self) -> f64 {
        self.inner.params().n_s
    }

    fn __repr__(&self) -> String {
        let p = self.inner.params();
        let s = |v: f64| deltac::Shortest(v).to_string();
        format!(
            "Cosmology(omega_m={}, omega_lambda={}, h={}, omega_b={}, sigma8={}, n_s={}, preset='{}')",
            s(p.omega_m),
            s(p.omega_lambda),
            s(p.h),
            s(p.omega_b),
            s(p.sigma8),
            s(p.n_s),
            preset_name(self.preset)
        )
    }

    fn __eq__(&self, other: &Bound<'_, PyAny>) -> bool {
        other
            .cast::<PyCosmology>()
            .is_ok_and(|o| o.get().bits() == self.bits())
    }

    fn __hash__(&self) -> u64 {
        let mut h = std::collections::hash_map::DefaultHasher::new();
        self.bits().hash(&mut h);
        h.finish()
    }

    #[allow(clippy::type_complexity)]
    fn __reduce__<'py>(
        slf: &Bound<'py, Self>,
    ) -> (
        Bound<'py, PyType>,
        (f64, f64, f64, f64, f64, f64, &'static str),
    ) {
        let me = slf.get();
        let p = me.inner.params();
        let args = (
            p.omega_m,
            p.omega_lambda,
            p.h,
            p.omega_b,
            p.sigma8,
            p.n_s,
            preset_name(me.preset),
        );
        (slf.get_type(), args)
    }

    fn __copy__(slf: PyRef<'_, Self>) -> PyRef<'_, Self> {
        slf
    }

    fn __deepcopy__<'py>(slf: PyRef<'py, Self>, _memo: &Bound<'py, PyAny>) -> PyRef<'py, Self> {
        slf
    }
}
