//! A power spectrum read from a two-column text table (k [h/Mpc], P [(Mpc/h)³]), as written
//! by CAMB (`*_matterpower.dat`) or CLASS (`*_pk.dat`): `#` starts a comment, blank lines are
//! skipped, extra columns are ignored.
//!
//! Interpolation: a natural cubic spline in (ln k, ln P). Beyond the table's ends — and above
//! an optional `k_max` — the spectrum is zero: the integrals stop there. Masses whose
//! integrals would need k outside the table are rejected with the limits (no silent
//! extrapolation).

use crate::error::{PeaksError, Result};
use crate::spectrum::{
    PowerSpectrum, SIGMA8_RADIUS, check_cut_keeps_sigma8, check_k_max, sigma8_amplitude,
    top_hat_variance,
};
use std::path::Path;

/// A cubic spline needs at least this many points.
const MIN_ROWS: usize = 4;

/// A tabulated P(k), spline-interpolated in (ln k, ln P).
#[derive(Debug, Clone, PartialEq)]
pub struct TabulatedSpectrum {
    source: String,
    ln_k: Vec<f64>,
    ln_p: Vec<f64>,
    second: Vec<f64>,
    ln_scale: f64,
    k_range: (f64, f64),
    k_max: Option<f64>,
}

impl TabulatedSpectrum {
    /// Reads a table from `path`, as given (no re-normalisation).
    ///
    /// Errors: unreadable file; a data line without two numbers; k not strictly increasing;
    /// k or P not finite and positive (each naming the file and line); fewer than 4 rows.
    pub fn from_file(path: &Path) -> Result<Self> {
        let name = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|source| PeaksError::SpectrumIo {
            path: name.clone(),
            source,
        })?;
        Self::parse(&text, &name)
    }

    /// Parses table text; `source` names it in errors (a path or `<memory>`).
    pub fn parse(text: &str, source: &str) -> Result<Self> {
        // A byte-order mark (as some editors write) is not part of the first line; other
        // invisible characters are shown escaped in the error.
        let text = text.strip_prefix('\u{feff}').unwrap_or(text);
        let mut ks = Vec::new();
        let mut ps = Vec::new();
        for (i, raw) in text.lines().enumerate() {
            let line = i + 1;
            let data = raw.split('#').next().unwrap_or("").trim();
            if data.is_empty() {
                continue;
            }
            let mut fields = data.split_whitespace().map(str::parse::<f64>);
            let (k, p) = match (fields.next(), fields.next()) {
                (Some(Ok(k)), Some(Ok(p))) => (k, p),
                _ => {
                    return Err(PeaksError::SpectrumParse {
                        path: source.to_string(),
                        line,
                        text: raw.escape_debug().to_string(),
                    });
                }
            };
            if !(k.is_finite() && k > 0.0 && p.is_finite() && p > 0.0) {
                return Err(PeaksError::SpectrumNonPositive {
                    path: source.to_string(),
                    line,
                    k,
                    power: p,
                });
            }
            if let Some(&previous) = ks.last()
                && k <= previous
            {
                return Err(PeaksError::SpectrumNotIncreasing {
                    path: source.to_string(),
                    line,
                    k,
                    previous,
                });
            }
            ks.push(k);
            ps.push(p);
        }
        if ks.len() < MIN_ROWS {
            return Err(PeaksError::SpectrumTooShort {
                path: source.to_string(),
                rows: ks.len(),
                min: MIN_ROWS,
            });
        }
        let ln_k: Vec<f64> = ks.iter().map(|k| k.ln()).collect();
        let ln_p: Vec<f64> = ps.iter().map(|p| p.ln()).collect();
        let second = natural_spline_second_derivatives(&ln_k, &ln_p);
        Ok(Self {
            source: source.to_string(),
            ln_k,
            ln_p,
            second,
            ln_scale: 0.0,
            k_range: (ks[0], ks[ks.len() - 1]),
            k_max: None,
        })
    }

    /// The same table with all integrals stopping at `k_max` (h/Mpc). The paper's tables
    /// are reproduced with the shipped CAMB table and `k_max = 1000`.
    ///
    /// Errors: `k_max` outside (k_first, k_last].
    pub fn with_k_max(mut self, k_max: f64) -> Result<Self> {
        let k_max = check_k_max(k_max, self.valid_k_range())?;
        check_cut_keeps_sigma8(
            &|k| self.power(k),
            self.integration_limits(),
            k_max,
            &self.ln_k,
        )?;
        self.k_max = Some(k_max);
        Ok(self)
    }

    /// Rescales the table so that its top-hat σ(8 Mpc/h), integrated over the current
    /// integration limits, equals `sigma8`.
    pub fn normalised_to(mut self, sigma8: f64) -> Result<Self> {
        crate::error::check("sigma8", sigma8, "finite and > 0", |s| s > 0.0)?;
        let (lo, hi) = self.integration_limits();
        self.ln_scale = 0.0;
        let factor = sigma8_amplitude(&|k| self.power(k), (lo, hi), &self.ln_k, sigma8)?;
        self.ln_scale = factor.ln();
        Ok(self)
    }

    /// The top-hat σ(8 Mpc/h) of the table as it stands (over its integration limits).
    pub fn sigma8(&self) -> f64 {
        let (lo, hi) = self.integration_limits();
        top_hat_variance(&|k| self.power(k), (lo, hi), SIGMA8_RADIUS, &self.ln_k).sqrt()
    }

    /// The factor applied by [`TabulatedSpectrum::normalised_to`] (1 if never normalised).
    pub fn normalisation_factor(&self) -> f64 {
        self.ln_scale.exp()
    }

    /// Where the table came from (path or `<memory>`).
    pub fn source(&self) -> &str {
        &self.source
    }

    /// Number of rows.
    pub fn len(&self) -> usize {
        self.ln_k.len()
    }

    /// Always false: a table has at least 4 rows.
    pub fn is_empty(&self) -> bool {
        self.ln_k.is_empty()
    }

    /// Spline value of ln P at ln k (inside the table).
    fn ln_power(&self, x: f64) -> f64 {
        let n = self.ln_k.len();
        let i = self.ln_k.partition_point(|&v| v <= x).clamp(1, n - 1) - 1;
        let (x0, x1) = (self.ln_k[i], self.ln_k[i + 1]);
        let h = x1 - x0;
        let a = (x1 - x) / h;
        let b = (x - x0) / h;
        a * self.ln_p[i]
            + b * self.ln_p[i + 1]
            + ((a * a * a - a) * self.second[i] + (b * b * b - b) * self.second[i + 1]) * h * h
                / 6.0
    }
}

impl PowerSpectrum for TabulatedSpectrum {
    fn power(&self, k: f64) -> f64 {
        let (lo, hi) = self.integration_limits();
        if k >= lo && k <= hi {
            (self.ln_power(k.ln().clamp(self.ln_k[0], self.ln_k[self.ln_k.len() - 1]))
                + self.ln_scale)
                .exp()
        } else {
            0.0
        }
    }
    fn valid_k_range(&self) -> (f64, f64) {
        self.k_range
    }
    fn k_max(&self) -> Option<f64> {
        self.k_max
    }
    fn ln_k_breakpoints(&self) -> &[f64] {
        &self.ln_k
    }
}

/// Second derivatives of the natural cubic spline through (x, y) (tridiagonal solve).
fn natural_spline_second_derivatives(x: &[f64], y: &[f64]) -> Vec<f64> {
    let n = x.len();
    let mut m = vec![0.0; n];
    let mut c = vec![0.0; n];
    let mut d = vec![0.0; n];
    // interior equations: h_{i-1} m_{i-1} + 2(h_{i-1}+h_i) m_i + h_i m_{i+1} = 6(Δ_i − Δ_{i−1})
    for i in 1..n - 1 {
        let h0 = x[i] - x[i - 1];
        let h1 = x[i + 1] - x[i];
        let rhs = 6.0 * ((y[i + 1] - y[i]) / h1 - (y[i] - y[i - 1]) / h0);
        let diag = 2.0 * (h0 + h1) - h0 * c[i - 1];
        c[i] = h1 / diag;
        d[i] = (rhs - h0 * d[i - 1]) / diag;
    }
    for i in (1..n - 1).rev() {
        m[i] = d[i] - c[i] * m[i + 1];
    }
    m
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A natural spline reproduces a straight line exactly (ln P linear in ln k = power law).
    const POWER_LAW_TOL: f64 = 1e-13;

    #[test]
    fn power_law_table_is_reproduced_between_nodes() {
        let text: String = (0..20)
            .map(|i| {
                let k = 10f64.powf(-3.0 + 0.25 * i as f64);
                format!("{k:e} {:e}\n", 3.0 * k.powf(-1.5))
            })
            .collect();
        let t = TabulatedSpectrum::parse(&text, "<memory>").unwrap();
        for &k in &[1.3e-3, 0.0371, 2.2, 50.0] {
            let want = 3.0 * f64::powf(k, -1.5);
            assert!((t.power(k) / want - 1.0).abs() < POWER_LAW_TOL, "k = {k}");
        }
        assert_eq!(t.power(1e-4), 0.0, "zero below the table");
    }
}
