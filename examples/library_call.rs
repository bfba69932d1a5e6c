//! Δ_c from Rust, stage by stage: a collapse context at (cosmology, z_c, seed), then Δ_c for
//! (initial profile, virialized profile), with the library's `deltac` crate. Prints the
//! top-hat's 18π² in Einstein–de Sitter, then a power law at the no-crossing limit into NFW
//! halos of three concentrations in the paper's ΛCDM. Run with
//!
//!     cargo run --release -p deltac-suite --example library_call

use deltac::{CentralRatio, Cosmology, Evaluator, FinalSpec, InitialSpec, Method, SeedChoice};

/// One NFW halo of the example: its concentration c, Δ_c over ρ_c and R_vir/R_ta.
pub type Halo = (f64, f64, f64);

/// The example's numbers: the E-dS top-hat Δ_c, then each halo.
pub fn run() -> Result<(f64, Vec<Halo>), deltac::Error> {
    let eval = Evaluator::new();
    let eds = eval.context(&Cosmology::eds(), 0.0, SeedChoice::Exact)?;
    let top_hat = eval.virialize(&eds, &InitialSpec::TopHat, &FinalSpec::TopHat, Method::Auto)?;
    println!(
        "top-hat in E-dS: Δ_c = {:.5} (18π² = 177.65288)",
        top_hat.delta_c.critical
    );
    let context = eval.context(&Cosmology::wmap7(), 0.0, SeedChoice::Exact)?;
    let peak = InitialSpec::PowerLaw {
        beta: 1.0,
        central_ratio: CentralRatio::Max,
    };
    let mut halos = Vec::new();
    for concentration in [4.0, 6.0, 8.0] {
        let halo = FinalSpec::Nfw { concentration };
        let v = eval.virialize(&context, &peak, &halo, Method::Auto)?;
        println!(
            "β = 1 at the no-crossing limit into NFW c = {concentration}: Δ_c = {:.4} over ρ_c, R_vir/R_ta = {:.4}",
            v.delta_c.critical, v.radius_ratio
        );
        halos.push((concentration, v.delta_c.critical, v.radius_ratio));
    }
    Ok((top_hat.delta_c.critical, halos))
}

fn main() -> Result<(), deltac::Error> {
    run().map(|_| ())
}
