//! The initial (linear, E-dS growing-mode) overdensity profile of a peak.

/// An initial profile δ̄_i(x)/δ̄_i(R_i) on x = r_i/R_i ∈ [0, 1].
///
/// `shape(1) = 1` and the shape is non-increasing, so `central_ratio() ≥ 1`. Implementations
/// clamp `x` to [0, 1]; a NaN argument (a caller's bug) propagates. The local overdensity follows from δ = (x/3) dδ̄/dx + δ̄ (the derivative
/// of the volume average eq:vol_avg).
pub trait InitialProfile: Send + Sync + std::fmt::Debug {
    /// Volume-averaged overdensity δ̄_i(x)/δ̄_i(R_i) (eq:initial_density_profile for the power law).
    #[doc(alias = "delta_bar")]
    fn shape(&self, x: f64) -> f64;

    /// Local overdensity δ_i(x)/δ̄_i(R_i) = (x/3) d shape/dx + shape.
    #[doc(alias = "delta_local")]
    fn local_shape(&self, x: f64) -> f64;

    /// Central ratio δ̄_i(0)/δ̄_i(R_i) ≥ 1.
    fn central_ratio(&self) -> f64;

    /// Depth below the centre, Δ = central_ratio − shape(x) ≥ 0 (eq:def_of_delta).
    ///
    /// Implementations override this with a form free of cancellation where they can: the
    /// E-dS mapping near Θ_ta → 2π (appendix A) needs Δ to full relative precision at small x.
    #[doc(alias = "Delta")]
    fn depth(&self, x: f64) -> f64 {
        self.central_ratio() - self.shape(x)
    }

    /// The moment m₄ = 5∫₀¹ x⁴ shape(x) dx of the energy identity (issue 19): the total
    /// energy at turn-around is B = 𝔛_ta[(5/3)(δ̄_i(R_i)/a_i) m₄ − Ω_k/Ω_m], whatever crosses.
    /// 1 for the top-hat.
    ///
    /// `None` (the default) where the profile has no exact form; callers then integrate
    /// `shape` (`collapse::quartic_moment` does, with a checked quadrature).
    #[doc(alias = "m4")]
    fn quartic_moment(&self) -> Option<f64> {
        None
    }
}
