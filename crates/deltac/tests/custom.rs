//! Profiles written by the caller (`InitialSpec::Custom`, `FinalSpec::Custom`) go through the
//! same pipeline as the built-in ones, and the evaluator's memory bound changes no number.

use std::sync::Arc;

use deltac::{
    CentralRatio, Cosmology, Evaluator, FinalSpec, InitialSpec, Method, Request, SeedChoice,
};
use profiles::InitialProfile;

/// A profile the library does not know: δ̄_i(x)/δ̄_i(R_i) = 1 + (C − 1)(e^{−x²/w²} − e^{−1/w²})
/// / (1 − e^{−1/w²}), a Gaussian core (non-increasing, 1 at x = 1, C at the centre).
#[derive(Debug)]
struct GaussianCore {
    central_ratio: f64,
    width: f64,
}

impl GaussianCore {
    fn bump(&self, x: f64) -> f64 {
        let edge = (-1.0 / (self.width * self.width)).exp();
        ((-x * x / (self.width * self.width)).exp() - edge) / (1.0 - edge)
    }
}

impl InitialProfile for GaussianCore {
    fn shape(&self, x: f64) -> f64 {
        1.0 + (self.central_ratio - 1.0) * self.bump(x.clamp(0.0, 1.0))
    }
    fn local_shape(&self, x: f64) -> f64 {
        let x = x.clamp(0.0, 1.0);
        let w2 = self.width * self.width;
        let edge = (-1.0 / w2).exp();
        let slope =
            (self.central_ratio - 1.0) * (-2.0 * x / w2) * (-x * x / w2).exp() / (1.0 - edge);
        x / 3.0 * slope + self.shape(x)
    }
    fn central_ratio(&self) -> f64 {
        self.central_ratio
    }
}

#[test]
fn a_custom_copy_of_a_built_in_profile_gives_its_numbers_bit_for_bit() {
    let eval = Evaluator::new();
    let ctx = eval
        .context(&Cosmology::wmap7(), 0.5, SeedChoice::Exact)
        .unwrap();
    let (beta, ratio) = (1.5, 1.3);
    let built_in = InitialSpec::PowerLaw {
        beta,
        central_ratio: CentralRatio::Value(ratio),
    };
    let custom = InitialSpec::Custom(Arc::new(profiles::PowerLaw::new(beta, ratio).unwrap()));
    let nfw = FinalSpec::Nfw { concentration: 7.0 };
    let custom_nfw = FinalSpec::Custom(Arc::new(profiles::Nfw::new(7.0).unwrap()));
    for method in [Method::Auto, Method::Energy, Method::Analytic] {
        let a = eval.virialize(&ctx, &built_in, &nfw, method).unwrap();
        let b = eval.virialize(&ctx, &custom, &custom_nfw, method).unwrap();
        assert_eq!(a, b, "{method:?}");
    }
}

#[test]
fn a_profile_the_library_does_not_know_collapses_by_the_identity_and_the_mapping() {
    let eval = Evaluator::new();
    let ctx = eval
        .context(&Cosmology::wmap7(), 0.0, SeedChoice::Exact)
        .unwrap();
    // Below the no-crossing limit (1.4795 at z_c = 0): the mapping splits B, and the energy
    // identity's B must equal its 𝒰_ta − 𝒦_ta + ζ𝒰_ta^Λ (tests/energy_identity.rs: 1.9e-14
    // over 300 built-in cases; here m₄ comes from the library's quadrature of the shape).
    let core = InitialSpec::Custom(Arc::new(GaussianCore {
        central_ratio: 1.4,
        width: 0.4,
    }));
    let halo = FinalSpec::Nfw { concentration: 5.0 };
    let analytic = eval
        .virialize(&ctx, &core, &halo, Method::Analytic)
        .unwrap();
    let energy = eval.virialize(&ctx, &core, &halo, Method::Energy).unwrap();
    assert_eq!(analytic.solver, deltac::Solver::Analytic);
    assert!(energy.turnaround.is_none());
    let rel = (analytic.binding / energy.binding - 1.0).abs();
    assert!(
        rel < 1e-10,
        "B: mapping {} vs identity {}",
        analytic.binding,
        energy.binding
    );
    let rel = (analytic.delta_c.critical / energy.delta_c.critical - 1.0).abs();
    assert!(rel < 1e-9, "Δ_c differs by {rel}");
    // A concentrated core is less bound than a top-hat: Δ_c below the top-hat's.
    assert!(energy.delta_c.critical < ctx.top_hat().delta_c);
}

#[test]
fn a_bounded_evaluator_gives_the_unbounded_ones_numbers() {
    let (small, big) = (Evaluator::bounded(2), Evaluator::new());
    let cosmo = Cosmology::planck18();
    let request = Request::new(
        InitialSpec::PowerLaw {
            beta: 1.0,
            central_ratio: CentralRatio::Max,
        },
        FinalSpec::Einasto {
            alpha: 0.18,
            concentration: 6.0,
        },
    );
    for round in 0..2 {
        for k in 0..6 {
            let z = 0.5 * k as f64;
            let a = small
                .evaluate(&cosmo, z, SeedChoice::Exact, &request)
                .unwrap();
            let b = big
                .evaluate(&cosmo, z, SeedChoice::Exact, &request)
                .unwrap();
            assert_eq!(a.delta_c, b.delta_c, "round {round}, z_c = {z}");
            assert_eq!(a.binding, b.binding);
        }
        small.clear();
    }
}

#[test]
fn a_spectrum_stage_without_a_peak_is_refused_not_empty() {
    let eval = Evaluator::new();
    let request = Request {
        stage: deltac::Stage::Spectrum,
        ..Request::new(InitialSpec::TopHat, FinalSpec::TopHat)
    };
    let e = eval
        .evaluate(&Cosmology::wmap7(), 0.0, SeedChoice::Exact, &request)
        .unwrap_err();
    assert!(
        matches!(
            &e,
            deltac::Error::Invalid {
                field: deltac::Field::Stage,
                ..
            }
        ),
        "{e}"
    );
}
