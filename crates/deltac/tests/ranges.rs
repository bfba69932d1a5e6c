//! The library refuses what has no meaning before running it, naming the run-file key and
//! the value as given (the same words as the CLI and the Python package).

use cosmo::Cosmology;
use deltac::{
    CentralRatio, Evaluator, FinalSpec, InitialSpec, Method, PeakSpec, Request, SeedChoice,
    ShellConfig, Smoothing, SpectrumChoice,
};

fn refused(initial: InitialSpec, final_profile: FinalSpec, shells: ShellConfig) -> String {
    let request = Request {
        shells,
        method: Method::Shells,
        ..Request::new(initial, final_profile)
    };
    Evaluator::new()
        .evaluate(&Cosmology::wmap7(), 0.0, SeedChoice::Exact, &request)
        .expect_err("must be refused")
        .to_string()
}

fn power_law(central_ratio: f64) -> InitialSpec {
    InitialSpec::PowerLaw {
        beta: 1.0,
        central_ratio: CentralRatio::Value(central_ratio),
    }
}

const NFW: FinalSpec = FinalSpec::Nfw { concentration: 5.0 };

#[test]
fn shell_settings_and_central_ratios_are_refused_up_front() {
    let tiny_sphere = ShellConfig {
        inner_radius: 1e-300,
        ..ShellConfig::default()
    };
    assert_eq!(
        refused(power_law(3.0), NFW, tiny_sphere),
        "shells.inner_radius = 1e-300: allowed 1e-4 ≤ r_in ≤ 0.1 (a fraction of the outer \
         radius at the centre's collapse)"
    );
    let e = refused(power_law(1e308), NFW, ShellConfig::default());
    assert!(
        e.starts_with("initial.central_ratio = 1e308: the shell code runs central ratios ≤ 100"),
        "{e}"
    );
    let e = refused(
        power_law(2.0),
        FinalSpec::Einasto {
            alpha: 1.0,
            concentration: 1000.0,
        },
        ShellConfig::default(),
    );
    assert_eq!(
        e,
        "final.concentration = 1000: allowed 0 < c ≤ 100 (simulated halos: 3–30)"
    );
}

#[test]
fn a_peak_too_peaked_for_the_shell_code_is_blamed_on_its_smoothing_scale() {
    // M = 10¹⁵ M_⊙/h with M_f/M = 10⁻⁹ solves to a central ratio of 132 at z_c = 0 (BBKS
    // profile, App. B): refused after the ν solve, before the shell code starts.
    let peak = InitialSpec::Peak(PeakSpec {
        mass_msun_h: Some(1e15),
        smoothing: Smoothing::Ratio(1e-9),
        spectrum: SpectrumChoice::EisensteinHu,
        k_max_h_mpc: None,
        growth: deltac::GrowthChoice::CarrollPressTurner,
    });
    let e = refused(peak, NFW, ShellConfig::default());
    assert!(
        e.starts_with(
            "initial.smoothing_mass_ratio = 1e-9: gives the central ratio δ̄_i(0)/δ̄_i(R_i) = 132."
        ),
        "{e}"
    );
}
