//! Profiles read from tables: an initial shape δ̄_i(x)/δ̄_i(R_i) and a final density ϱ(w).
//!
//! Both are interpolated with Steffen's monotone cubic ([`numerics::monotone_cubic`]): C¹, no
//! spurious extrema, monotone wherever the table is. Tables come from a CSV file (two columns,
//! `#` comment lines, an optional header line; see `table.rs`) or from points.

use std::path::Path;

use crate::quadrature::integrate;
use crate::table::{Source, check_columns, check_increasing, read_csv};
use crate::{FinalProfile, InitialProfile, ProfileError};
use numerics::MonotoneCubic;

/// Fewest points a table may have (Steffen's end slopes use two intervals; four points give
/// at least one interior node).
pub const MIN_POINTS: usize = 4;

/// How far the first x (last x, last w) may sit from 0 (1, 1) before the table is refused; a
/// value within it is snapped to the exact end point.
pub const END_TOLERANCE: f64 = 1e-9;

/// Initial profile interpolated from a table of (x, δ̄_i(x)/δ̄_i(R_i)).
///
/// Rules checked on load: at least [`MIN_POINTS`] finite points; x strictly increasing from 0
/// to 1 (each end within [`END_TOLERANCE`], then snapped); shape non-increasing and positive.
///
/// Normalisation rule: the shape column is always divided by its value at x = 1, so
/// shape(1) = 1 exactly. A table already normalised to within 1e-6 is changed only at that
/// level; any other table is read as δ̄_i(x) in arbitrary units and so becomes
/// δ̄_i(x)/δ̄_i(R_i), the quantity the profile is defined as. [`Self::edge_value`] reports the
/// divisor.
///
/// The local shape is (x/3) s′(x) + s(x) from the interpolant's continuous derivative s′; the
/// depth is interpolated from the column s(0) − s(xₖ) (no cancellation at small x).
#[derive(Debug, Clone, PartialEq)]
pub struct TabulatedInitial {
    shape: MonotoneCubic,
    depth: MonotoneCubic,
    central_ratio: f64,
    edge_value: f64,
}

impl TabulatedInitial {
    /// Reads and validates a CSV table of (x, shape).
    ///
    /// # Errors
    /// [`ProfileError::Io`] for an unreadable file, [`ProfileError::Table`] naming the file and
    /// line for a malformed line or a broken rule, [`ProfileError::TooFewPoints`].
    pub fn from_csv(path: &Path) -> Result<Self, ProfileError> {
        let (x, shape, source) = read_csv(path)?;
        Self::build(x, shape, &source)
    }

    /// Validates and interpolates points (x, shape).
    ///
    /// # Errors
    /// [`ProfileError::InvalidPoint`] naming the index for a broken rule,
    /// [`ProfileError::TooFewPoints`], [`ProfileError::LengthMismatch`].
    pub fn from_points(x: Vec<f64>, shape: Vec<f64>) -> Result<Self, ProfileError> {
        Self::build(x, shape, &Source::Points)
    }

    /// The table's shape at x = 1 before normalisation (1 for a normalised table).
    pub fn edge_value(&self) -> f64 {
        self.edge_value
    }

    fn build(mut x: Vec<f64>, shape: Vec<f64>, source: &Source) -> Result<Self, ProfileError> {
        check_columns(&x, &shape, source, MIN_POINTS)?;
        let last = x.len() - 1;
        if x[0].abs() > END_TOLERANCE {
            return Err(source.error(0, format!("first x = {} must be 0", x[0])));
        }
        if (x[last] - 1.0).abs() > END_TOLERANCE {
            return Err(source.error(last, format!("last x = {} must be 1", x[last])));
        }
        x[0] = 0.0;
        x[last] = 1.0;
        check_increasing(&x, source, "x")?;
        for k in 1..shape.len() {
            if shape[k] > shape[k - 1] {
                return Err(source.error(
                    k,
                    format!(
                        "shape = {} exceeds the previous shape = {}: the profile must be non-increasing",
                        shape[k],
                        shape[k - 1]
                    ),
                ));
            }
        }
        let edge_value = shape[last];
        if edge_value <= 0.0 {
            return Err(source.error(
                last,
                format!("shape at x = 1 is {edge_value}; it must be > 0 (an overdense peak)"),
            ));
        }
        let depth: Vec<f64> = shape.iter().map(|s| (shape[0] - s) / edge_value).collect();
        let scaled: Vec<f64> = shape.iter().map(|s| s / edge_value).collect();
        let central_ratio = scaled[0];
        Ok(Self {
            shape: MonotoneCubic::new(x.clone(), scaled),
            depth: MonotoneCubic::new(x, depth),
            central_ratio,
            edge_value,
        })
    }
}

impl InitialProfile for TabulatedInitial {
    fn shape(&self, x: f64) -> f64 {
        self.shape.value(x)
    }
    fn local_shape(&self, x: f64) -> f64 {
        let x = x.clamp(0.0, 1.0);
        x / 3.0 * self.shape.derivative(x) + self.shape.value(x)
    }
    fn central_ratio(&self) -> f64 {
        self.central_ratio
    }
    fn depth(&self, x: f64) -> f64 {
        self.depth.value(x)
    }
}

/// Final profile interpolated from a table of (w, density) in any units.
///
/// Rules checked on load: at least [`MIN_POINTS`] finite points; w strictly increasing, the
/// first w > 0 and the last w = 1 (within [`END_TOLERANCE`], then snapped); density > 0 and
/// non-increasing outward (a virialized halo is densest at its centre).
///
/// * Interpolation: Steffen's monotone cubic in (ln w, ln ρ), so the density stays positive
///   and power laws are exact.
/// * Inner end: below the first tabulated w₀ the density continues as the power law
///   ρ₀ (w/w₀)^{−γ} with γ = −d ln ρ/d ln w of the interpolant at w₀ (a C¹ join). γ must be
///   < 5/2, the slope at which 𝒰_vir (eq:zeta) diverges (the mass diverges at 3).
/// * Normalisation: the density is divided by 3∫₀¹ ρ w² dw, so 𝓜(1) = 1 (eq:def_m, eq:def_rho).
///
/// 𝓜 is integrated node to node by tanh-sinh; 𝒰_vir and 𝒰^Λ_vir are computed once at load,
/// interval by interval (the interpolant is only C¹ at the nodes, so a quadrature across them
/// would converge slowly), with the inner power law in closed form.
#[derive(Debug, Clone, PartialEq)]
pub struct TabulatedFinal {
    log_density: MonotoneCubic,
    /// Tabulated radii wₖ (the interpolant's nodes are their logarithms).
    radii: Vec<f64>,
    /// w₀, the first tabulated radius.
    inner_w: f64,
    /// ρ₀, the raw density at w₀.
    inner_density: f64,
    /// γ, the inner power-law slope.
    inner_slope: f64,
    /// Raw mass 3∫₀^{wₖ} ρ t² dt at each node.
    cumulative: Vec<f64>,
    potential: f64,
    lambda_potential: f64,
}

impl TabulatedFinal {
    /// Reads and validates a CSV table of (w, density).
    ///
    /// # Errors
    /// [`ProfileError::Io`], [`ProfileError::Table`] naming the file and line (a density
    /// that rises outward among them), [`ProfileError::TooFewPoints`].
    pub fn from_csv(path: &Path) -> Result<Self, ProfileError> {
        let (w, density, source) = read_csv(path)?;
        Self::build(w, density, &source)
    }

    /// Validates and interpolates points (w, density).
    ///
    /// # Errors
    /// [`ProfileError::InvalidPoint`] naming the index, [`ProfileError::TooFewPoints`],
    /// [`ProfileError::LengthMismatch`].
    pub fn from_points(w: Vec<f64>, density: Vec<f64>) -> Result<Self, ProfileError> {
        Self::build(w, density, &Source::Points)
    }

    /// The inner power-law slope γ used below the first tabulated radius.
    pub fn inner_slope(&self) -> f64 {
        self.inner_slope
    }

    fn build(mut w: Vec<f64>, density: Vec<f64>, source: &Source) -> Result<Self, ProfileError> {
        check_columns(&w, &density, source, MIN_POINTS)?;
        let last = w.len() - 1;
        if w[0] <= 0.0 {
            let reason = format!(
                "first w = {} must be > 0 (the density is continued inward as a power law)",
                w[0]
            );
            return Err(source.error(0, reason));
        }
        if (w[last] - 1.0).abs() > END_TOLERANCE {
            return Err(source.error(last, format!("last w = {} must be 1", w[last])));
        }
        w[last] = 1.0;
        check_increasing(&w, source, "w")?;
        if let Some(k) = density.iter().position(|&d| d <= 0.0) {
            return Err(source.error(k, format!("density = {} must be > 0", density[k])));
        }
        // A virialized halo is densest at its centre: a density that rises outward is no
        // equilibrium profile (and its mass would not be the halo's), so it is refused.
        if let Some(k) = (1..density.len()).find(|&k| density[k] > density[k - 1]) {
            return Err(source.error(
                k,
                format!(
                    "density = {} at w = {} rises above the previous density = {} at w = {}: \
                     a virialized profile must not increase outward",
                    density[k],
                    w[k],
                    density[k - 1],
                    w[k - 1]
                ),
            ));
        }
        let log_density = MonotoneCubic::new(
            w.iter().map(|v| v.ln()).collect(),
            density.iter().map(|d| d.ln()).collect(),
        );
        let inner_slope = -log_density.first_slope();
        if inner_slope >= 2.5 {
            return Err(source.error(
                0,
                format!("inner log slope gamma = {inner_slope} must be < 2.5 (U_vir diverges)"),
            ));
        }
        let mut profile = Self {
            log_density,
            radii: w.clone(),
            inner_w: w[0],
            inner_density: density[0],
            inner_slope,
            cumulative: Vec::with_capacity(w.len()),
            potential: 0.0,
            lambda_potential: 0.0,
        };
        let mut mass = profile.inner_raw_mass(w[0]);
        profile.cumulative.push(mass);
        for pair in w.windows(2) {
            mass += profile.segment_raw_mass(pair[0], pair[1]);
            profile.cumulative.push(mass);
        }
        profile.potential = profile.potential_by_segments();
        profile.lambda_potential = profile.lambda_potential_by_segments();
        Ok(profile)
    }

    /// Raw (unnormalised) density.
    fn raw_density(&self, w: f64) -> f64 {
        if w < self.inner_w {
            self.inner_density * (w / self.inner_w).powf(-self.inner_slope)
        } else {
            self.log_density.value(w.ln()).exp()
        }
    }

    /// 3∫₀^w ρ t² dt for w ≤ w₀ (inner power law, closed form).
    fn inner_raw_mass(&self, w: f64) -> f64 {
        let g = self.inner_slope;
        3.0 * self.inner_density * self.inner_w.powi(3) * (w / self.inner_w).powf(3.0 - g)
            / (3.0 - g)
    }

    /// 3∫_a^b ρ t² dt within one interpolation interval.
    fn segment_raw_mass(&self, a: f64, b: f64) -> f64 {
        3.0 * integrate(|t| self.raw_density(t) * t * t, a, b)
    }

    /// Total raw mass 3∫₀¹ ρ t² dt, the normalisation.
    fn total(&self) -> f64 {
        self.cumulative[self.cumulative.len() - 1]
    }

    /// eq:zeta: inner power law in closed form, 5 𝓜₀ ϱ₀ w₀²/(5 − 2γ), then interval by interval.
    fn potential_by_segments(&self) -> f64 {
        let g = self.inner_slope;
        let w0 = self.inner_w;
        let inner = 5.0 * self.enclosed_mass(w0) * self.density(w0) * w0 * w0 / (5.0 - 2.0 * g);
        let outer: f64 = self
            .nodes()
            .windows(2)
            .map(|p| 5.0 * integrate(|w| self.enclosed_mass(w) * self.density(w) * w, p[0], p[1]))
            .sum();
        inner + outer
    }

    /// eq:U_lam_non_dim: inner power law in closed form, 5 ϱ₀ w₀⁵/(5 − γ), then by interval.
    fn lambda_potential_by_segments(&self) -> f64 {
        let w0 = self.inner_w;
        let inner = 5.0 * self.density(w0) * w0.powi(5) / (5.0 - self.inner_slope);
        let outer: f64 = self
            .nodes()
            .windows(2)
            .map(|p| 5.0 * integrate(|w| self.density(w) * w.powi(4), p[0], p[1]))
            .sum();
        inner + outer
    }

    /// Tabulated radii wₖ.
    fn nodes(&self) -> &[f64] {
        &self.radii
    }
}

impl FinalProfile for TabulatedFinal {
    /// ρ(w)/(3∫₀¹ ρ t² dt); +∞ at w = 0 if γ > 0.
    fn density(&self, w: f64) -> f64 {
        self.raw_density(w.clamp(0.0, 1.0)) / self.total()
    }

    /// 𝓜(w): closed form inside w₀, else the node's cumulative mass plus one partial interval.
    fn enclosed_mass(&self, w: f64) -> f64 {
        let w = w.clamp(0.0, 1.0);
        if w <= self.inner_w {
            return self.inner_raw_mass(w) / self.total();
        }
        let k = self.radii.partition_point(|&r| r <= w).max(1) - 1;
        (self.cumulative[k] + self.segment_raw_mass(self.radii[k], w)) / self.total()
    }

    fn potential_energy(&self) -> f64 {
        self.potential
    }

    fn lambda_potential_energy(&self) -> f64 {
        self.lambda_potential
    }
}
