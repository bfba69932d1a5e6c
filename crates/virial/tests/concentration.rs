//! Concentration–mass relations and NFW mass conversions against Colossus 1.4
//! (`data/concentration_colossus.csv`, `data/nfw_conversion_colossus.csv`, made by
//! `scripts/concentration_reference.py`), round trips, and properties.

use cosmo::{Cosmology, CosmologyParams};
use peaks::{EhForm, EisensteinHu};
use proptest::prelude::*;
use std::collections::BTreeMap;
use std::sync::LazyLock;
use virial::{ConcentrationModel, MassDefinition, concentration, convert_nfw};

/// Largest |c_rust/c_colossus − 1| allowed, every model and definition (the brief asks for
/// 1e-3; the agreement is better, so the test holds it to 1e-4). Both sides use the same EH98
/// transfer function (T_CMB = 2.726 K on both), the same σ8 normalisation and the same
/// formulas; the reference was made with Colossus's numerical resolution raised (see the
/// CSV header: σ integrals to 1e-7, finer σ(R) and D(z) splines), and what is left is
/// Colossus's interpolation: n_eff and α_eff are derivatives of its σ(R) and D(z) splines,
/// and G⁻¹ comes from a bicubic spline on an 80 × 40 (log G, n) grid (good to ≲ 5e-6), where
/// deltac differentiates σ by a five-point stencil, uses the exact growth rate and solves
/// G(x) = rhs by Brent. Measured: ≤ 2.5e-5 for diemer19, ≤ 6e-8 for duffy08 (5e-8 in 500c,
/// from Colossus's interpolated NFW x_Δ). With Colossus's default resolution diemer19 is off
/// by up to 1.14e-3 (n_eff from its 18-bin σ spline is off by up to 5e-3): the reason for
/// raising it.
const COLOSSUS_TOL: f64 = 1e-4;
/// Largest relative difference from Colossus's `changeMassDefinition`, in M and in c:
/// Colossus finds x = r/r_s from a cubic spline of 1000 points in log x over 10⁻⁴…10⁴
/// (its stated accuracy is better than 1e-7), deltac by a root solve to round-off.
const CONVERSION_TOL: f64 = 1e-6;
/// A round trip 200c → vir → 200c solves two root problems to ~1e-15 in ln x; 1e-10 leaves
/// room for the conditioning of μ(x)/x³ at extreme concentrations.
const ROUND_TRIP_TOL: f64 = 1e-10;

fn data_path(name: &str) -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../data")
        .join(name)
}

fn rows(name: &str) -> Vec<Vec<String>> {
    let text = std::fs::read_to_string(data_path(name)).expect("reference file");
    text.lines()
        .filter(|l| !l.starts_with('#') && !l.trim().is_empty())
        .map(|l| l.split(',').map(str::to_owned).collect())
        .collect()
}

/// The script's three cosmologies, built from the same six numbers.
fn cosmology(name: &str) -> Cosmology {
    match name {
        "wmap7" => Cosmology::wmap7(),
        "planck18" => Cosmology::planck18(),
        "custom" => Cosmology::new(CosmologyParams {
            omega_m: 0.25,
            omega_lambda: 0.75,
            h: 0.72,
            omega_b: 0.04,
            sigma8: 0.9,
            n_s: 1.0,
        })
        .unwrap(),
        other => panic!("unknown cosmology {other}"),
    }
}

struct Setup {
    cosmo: Cosmology,
    spectrum: EisensteinHu,
}

static SETUPS: LazyLock<BTreeMap<&'static str, Setup>> = LazyLock::new(|| {
    ["wmap7", "planck18", "custom"]
        .into_iter()
        .map(|name| {
            let cosmo = cosmology(name);
            let spectrum = EisensteinHu::new(&cosmo, EhForm::Wiggles).unwrap();
            (name, Setup { cosmo, spectrum })
        })
        .collect()
});

fn parse(s: &str) -> f64 {
    s.parse().unwrap_or_else(|_| panic!("not a number: {s}"))
}

/// c from deltac for one reference row, and the row's Colossus value.
fn evaluate(row: &[String]) -> (f64, f64) {
    let [cosmo_name, model, mdef, z, mass, c_ref, _calibrated] = row else {
        panic!("bad row {row:?}");
    };
    let setup = &SETUPS[cosmo_name.as_str()];
    let model: ConcentrationModel = model.parse().unwrap();
    let c = concentration(
        model,
        &setup.cosmo,
        &setup.spectrum,
        parse(mass),
        parse(z),
        mdef.parse().unwrap(),
    )
    .unwrap_or_else(|e| panic!("{row:?}: {e}"));
    (c, parse(c_ref))
}

#[test]
fn concentrations_match_colossus() {
    let table = rows("concentration_colossus.csv");
    assert!(table.len() > 1000, "{} rows", table.len());
    // The rows that convert from 200c solve for the native mass (~12 model evaluations of
    // five σ integrals each): spread them over the available cores.
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get());
    let chunk = table.len().div_ceil(threads);
    let results: Vec<(f64, f64)> = std::thread::scope(|scope| {
        let handles: Vec<_> = table
            .chunks(chunk)
            .map(|rows| scope.spawn(move || rows.iter().map(|r| evaluate(r)).collect::<Vec<_>>()))
            .collect();
        handles
            .into_iter()
            .flat_map(|h| h.join().expect("worker panicked"))
            .collect()
    });
    let mut worst: BTreeMap<(String, String), (f64, String)> = BTreeMap::new();
    let mut failures = Vec::new();
    for (row, (c, c_ref)) in table.iter().zip(results) {
        let dev = (c / c_ref - 1.0).abs();
        let entry = worst
            .entry((row[1].clone(), row[2].clone()))
            .or_insert((0.0, String::new()));
        if dev > entry.0 {
            *entry = (
                dev,
                format!("{} z = {} M = {}: {c} vs {c_ref}", row[0], row[3], row[4]),
            );
        }
        if dev > COLOSSUS_TOL {
            failures.push(format!("{row:?}: deltac {c}, deviation {dev:.2e}"));
        }
    }
    for ((model, mdef), (dev, at)) in &worst {
        eprintln!("{model} {mdef}: max |c/c_colossus − 1| = {dev:.2e} ({at})");
    }
    assert!(
        failures.is_empty(),
        "{} rows off:\n{}",
        failures.len(),
        failures.join("\n")
    );
}

#[test]
fn nfw_conversions_match_colossus() {
    let table = rows("nfw_conversion_colossus.csv");
    assert!(!table.is_empty());
    let mut worst = 0.0f64;
    for row in &table {
        let [cosmo_name, z, m, c, from, to, m_ref, c_ref] = &row[..] else {
            panic!("bad row {row:?}");
        };
        let setup = &SETUPS[cosmo_name.as_str()];
        let (m2, c2) = convert_nfw(
            &setup.cosmo,
            parse(z),
            parse(m),
            parse(c),
            from.parse().unwrap(),
            to.parse().unwrap(),
        )
        .unwrap();
        let dev = (m2 / parse(m_ref) - 1.0)
            .abs()
            .max((c2 / parse(c_ref) - 1.0).abs());
        worst = worst.max(dev);
        assert!(
            dev < CONVERSION_TOL,
            "{row:?}: deltac ({m2}, {c2}), {dev:.2e}"
        );
    }
    eprintln!("NFW conversion: max relative deviation from Colossus {worst:.2e}");
}

#[test]
fn round_trip_200c_vir_200c() {
    let setup = &SETUPS["planck18"];
    let c200 = MassDefinition::Critical(200.0);
    for z in [0.0, 1.0, 6.0] {
        for (m, c) in [(1e8, 30.0), (1e12, 7.0), (1e15, 2.5), (1e13, 0.3)] {
            let (mv, cv) =
                convert_nfw(&setup.cosmo, z, m, c, c200, MassDefinition::Virial).unwrap();
            let (m2, c2) =
                convert_nfw(&setup.cosmo, z, mv, cv, MassDefinition::Virial, c200).unwrap();
            assert!((m2 / m - 1.0).abs() < ROUND_TRIP_TOL, "z {z} M {m}: {m2}");
            assert!((c2 / c - 1.0).abs() < ROUND_TRIP_TOL, "z {z} c {c}: {c2}");
        }
    }
}

#[test]
fn conversion_with_deltac_overdensity() {
    // The lead's use: Δ_c (relative to critical) from deltac as a mass definition.
    let cosmo = Cosmology::wmap7();
    let delta = virial::delta_c_top_hat(&cosmo, 0.0).unwrap();
    let to = MassDefinition::from(virial::Overdensity::Critical(delta));
    let (m, c) = convert_nfw(&cosmo, 0.0, 1e12, 7.0, MassDefinition::Critical(200.0), to).unwrap();
    // Δ_c ≈ 98 < 200: a larger, more concentrated-in-units-of-r_s halo.
    assert!(m > 1e12 && c > 7.0);
    let r = to.radius_mpc_h(&cosmo, 0.0, m).unwrap();
    assert!((to.mass_msun_h(&cosmo, 0.0, r).unwrap() / m - 1.0).abs() < 1e-14);
}

#[test]
fn errors_are_typed() {
    let setup = &SETUPS["wmap7"];
    let c200 = MassDefinition::Critical(200.0);
    assert!(matches!(
        "nfw".parse::<ConcentrationModel>(),
        Err(virial::VirialError::UnknownConcentrationModel { .. })
    ));
    for (m, z) in [
        (-1.0, 0.0),
        (f64::NAN, 0.0),
        (1e12, -1.0),
        (1e12, f64::INFINITY),
    ] {
        let e = concentration(
            ConcentrationModel::Diemer19,
            &setup.cosmo,
            &setup.spectrum,
            m,
            z,
            c200,
        )
        .unwrap_err();
        assert!(
            matches!(e, virial::VirialError::InvalidArgument { .. }),
            "{e}"
        );
    }
    let e = virial::duffy08(1e12, 0.0, MassDefinition::Critical(500.0)).unwrap_err();
    assert!(matches!(e, virial::VirialError::InvalidArgument { value, .. } if value == 500.0));
    let e = convert_nfw(
        &setup.cosmo,
        0.0,
        1e12,
        5.0,
        c200,
        MassDefinition::Mean(-3.0),
    )
    .unwrap_err();
    assert!(
        matches!(e, virial::VirialError::InvalidArgument { .. }),
        "{e}"
    );
    // A normalisation A(n) far below Diemer & Joyce's puts the right-hand side under G's
    // minimum (G ≈ 2.88 at x ≈ 0.57 for n = −1; here the right side is ≈ 0.05): no concentration.
    let params = virial::Diemer19Params {
        a_0: 0.01,
        ..virial::Diemer19Params::MEDIAN
    };
    let inputs = virial::Diemer19Inputs {
        nu: 1.0,
        n_eff: -1.0,
        alpha_eff: 1.0,
    };
    let e = virial::diemer19_from_inputs(inputs, &params, 1e12, 0.0).unwrap_err();
    assert!(
        matches!(e, virial::VirialError::NoDiemer19Solution { target, minimum, .. } if target < minimum),
        "{e}"
    );
}

#[test]
fn non_native_definition_is_consistent_with_the_native_fit() {
    // c_vir(M_vir) from diemer19, converted back to 200c, is diemer19's c200c at that M200c.
    let setup = &SETUPS["wmap7"];
    let c200 = MassDefinition::Critical(200.0);
    for (m, z) in [(1e10, 0.0), (1e14, 1.0)] {
        let c_vir = concentration(
            ConcentrationModel::Diemer19,
            &setup.cosmo,
            &setup.spectrum,
            m,
            z,
            MassDefinition::Virial,
        )
        .unwrap();
        let (m200, c_back) =
            convert_nfw(&setup.cosmo, z, m, c_vir, MassDefinition::Virial, c200).unwrap();
        let c_native = virial::diemer19_c200c(&setup.cosmo, &setup.spectrum, m200, z).unwrap();
        assert!(
            (c_back / c_native - 1.0).abs() < 1e-9,
            "{c_back} vs {c_native}"
        );
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(32))]

    /// Diemer & Joyce's c200c falls with mass at z = 0 from 10⁸ to 10¹⁴ M_⊙/h (the upturn
    /// sets in at ν ≳ 3, beyond this range).
    #[test]
    fn diemer19_decreases_with_mass(log_m in 8.0f64..14.0, step in 0.05f64..1.0) {
        let setup = &SETUPS["planck18"];
        let c = |lm: f64| {
            concentration(
                ConcentrationModel::Diemer19,
                &setup.cosmo,
                &setup.spectrum,
                10f64.powf(lm),
                0.0,
                MassDefinition::Critical(200.0),
            )
            .unwrap()
        };
        prop_assert!(c(log_m + step) < c(log_m));
    }

    /// Duffy et al. in 500c (not a native definition): converting the result back to 200c
    /// gives Duffy's own c200c at the converted mass.
    #[test]
    fn duffy08_conversion_is_self_consistent(log_m in 8.0f64..16.0, z in 0.0f64..6.0) {
        let cosmo = Cosmology::planck18();
        let spectrum = &SETUPS["planck18"].spectrum;
        let m = 10f64.powf(log_m);
        let c500 = MassDefinition::Critical(500.0);
        let c200 = MassDefinition::Critical(200.0);
        let c = concentration(ConcentrationModel::Duffy08, &cosmo, spectrum, m, z, c500).unwrap();
        let (m200, c_back) = convert_nfw(&cosmo, z, m, c, c500, c200).unwrap();
        let native = virial::duffy08(m200, z, c200).unwrap();
        prop_assert!((c_back / native - 1.0).abs() < 1e-9);
    }

    /// Converting to any definition and back returns the halo.
    #[test]
    fn conversion_round_trips(
        log_m in 6.0f64..16.0,
        c in 0.5f64..50.0,
        z in 0.0f64..10.0,
        delta in 50.0f64..2000.0,
        mean in any::<bool>(),
    ) {
        let cosmo = Cosmology::wmap7();
        let m = 10f64.powf(log_m);
        let to = if mean { MassDefinition::Mean(delta) } else { MassDefinition::Critical(delta) };
        let (m1, c1) = convert_nfw(&cosmo, z, m, c, MassDefinition::Virial, to).unwrap();
        let (m2, c2) = convert_nfw(&cosmo, z, m1, c1, to, MassDefinition::Virial).unwrap();
        prop_assert!((m2 / m - 1.0).abs() < ROUND_TRIP_TOL);
        prop_assert!((c2 / c - 1.0).abs() < ROUND_TRIP_TOL);
    }
}
