//! One end-to-end test per run file in runs/: run it through the binary (shell runs with the
//! reduced `--shells-count`/`--shells-safety` of `common`) and check its numbers against the
//! paper's closed forms, limits and tables, each by a path independent of the code under test.

mod common;

use common::{num, run_and_read};
use deltac_runs::plot::{Dash, Panel};
use std::collections::HashMap;
use std::f64::consts::PI;

/// Every run file must have its test below.
const TESTED: &[&str] = &[
    "fig_d_max_v_zc",
    "fig_delta_c_v_beta",
    "fig_delta_v_z",
    "fig_density_profiles_gen",
    "fig_density_profiles_gen_lower",
    "fig_example",
    "fig_ke_u_v_beta",
    "fig_mass_func",
    "fig_mass_func_realistic",
    "fig_non_dim_energies",
    "fig_nu_theta",
    "fig_physical_cond_at_ta",
    "fig_realistic_domain",
    "fig_realistic_planck18",
    "fig_results_gen",
    "fig_results_realistic",
    "fig_y_v_z",
    "fig_y_z_mapping_gen",
    "quickstart",
    "tab_mf_stuff",
    "tab_nu_table",
];

/// 2^{2/3}: the E-dS no-crossing limit (eq:t_ta_max; issue 3).
const EDS_LIMIT: f64 = 1.587_401_051_968_199_4;
/// Closed forms evaluated in f64 against the crates' root solves and quadratures.
const CLOSED_FORM_TOL: f64 = 1e-9;
/// The energy integrals of `collapse` are tanh-sinh to 1e-12, and the energy identities hold
/// to that: measured 3.1e-15 (fig_ke_u_v_beta) and 3.8e-15 (fig_non_dim_energies) on energies
/// up to 13, i.e. rounding; 1e-12 is the quadrature's own promise.
const IDENTITY_TOL: f64 = 1e-12;
/// The shell code against the energy identity at the tests' 300 shells and safety 3e-3: the
/// mass bins' bias (+2/N ≈ 7e-3, `tests/energy_identity.rs`) and the step error.
const REDUCED_IDENTITY_TOL: f64 = 2e-2;
/// Bryan & Norman's fit is good to about 1% (issue 3 allows 1.2%).
const BRYAN_NORMAN_TOL: f64 = 0.012;
/// The paper's tab:mf_stuff reproduced within 0.2% (issue 4).
const MF_TABLE_TOL: f64 = 2e-3;
/// The paper quotes (δ̄_i(0)/δ̄_i(R_i))_max = 1.479450 for (0.27, 0.73) at z_c = 0; issue 3
/// expects agreement to 5e-5.
const LCDM_LIMIT_Z0: f64 = 1.479450;
/// Tolerance of that comparison (issue 3).
const LCDM_LIMIT_TOL: f64 = 5e-5;
/// "Δ_c ≈ 100 today" for (0.27, 0.73) (issue 3; Bryan & Norman give 97.0).
const TOP_HAT_TODAY: f64 = 100.0;
/// How loosely "≈ 100" is meant.
const TOP_HAT_TODAY_TOL: f64 = 5.0;
/// The shell code's default energy tolerance (issue 5): a run above it is flagged.
const SHELL_ENERGY_TOL: f64 = 1e-3;
/// Energy drift allowed at the tests' reduced resolution (300 shells, safety 3e-3) for the
/// most crossing-heavy peaks (10^15 M⊙/h); the paper's resolution reaches ≤ 1e-5 (issue 5).
const REDUCED_ENERGY_TOL: f64 = 1e-2;

/// The E-dS seed for collapse at z_c = 0: δ_c = (3/5)(3π/2)^{2/3} with D = a (eq:di_ai_cr's
/// E-dS form, the linear collapse threshold 1.686).
fn eds_seed_z0() -> f64 {
    0.6 * (1.5 * PI).powf(2.0 / 3.0)
}

/// 5∫₀¹ x⁴ shape(x) dx for the power law C(1 − A x^β), A = 1 − 1/C (eq:initial_density_profile).
fn power_law_moment(c: f64, beta: f64) -> f64 {
    let a = 1.0 - 1.0 / c;
    c * (1.0 - 5.0 * a / (5.0 + beta))
}

/// 𝒰_vir of NFW by Simpson's rule on 5∫₀¹ 𝓜 ϱ w dw with eq:varrho_NFW and eq:M_NFW (an
/// independent path to eq:u_vir; the integrand is smooth on [0, 1]).
fn nfw_potential_by_simpson(c: f64) -> f64 {
    let norm = (1.0 + c).ln() - c / (1.0 + c);
    let m = |w: f64| ((1.0 + c * w).ln() - c * w / (1.0 + c * w)) / norm;
    // ϱ w = (1/3) c² / ((1 + cw)² norm)
    let f = |w: f64| 5.0 * m(w) * c * c / (3.0 * (1.0 + c * w).powi(2) * norm);
    let n = 4000;
    let h = 1.0 / n as f64;
    let mut s = f(0.0) + f(1.0);
    for i in 1..n {
        s += f(i as f64 * h) * if i % 2 == 1 { 4.0 } else { 2.0 };
    }
    s * h / 3.0
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

/// Run runs/NAME.toml; its results rows and the panels its figure is drawn from (rebuilt from
/// the point store, as `deltac collect` does).
fn run_with_panels(name: &str) -> (Vec<HashMap<String, String>>, Vec<Panel>) {
    let out = common::scratch(&format!("{name}-panels"));
    common::run_file(name, &out);
    let rows = common::read_csv(&out.join("results.csv"));
    let loaded = deltac_runs::resolve::load(&out.join("resolved.toml")).expect("resolved.toml");
    let (mut records, mut traces) = (Vec::new(), Vec::new());
    // the overrides the run was made with, as resolved.toml records them
    let provenance = loaded.run.deltac.clone().expect("provenance");
    let overrides = deltac_runs::resolve::Overrides {
        shells_count: provenance.shells_count,
        shells_safety: provenance.shells_safety,
    };
    let plan = deltac_runs::run::plan(&loaded, overrides).expect("plan");
    let store = deltac_runs::store::Store::open(&out).expect("the store opens");
    for p in &plan {
        let deltac_runs::points::Found::Valid(p) = store.read(&p.key, &p.inputs).expect("reads")
        else {
            panic!("point {} is stored and valid", p.key)
        };
        records.push(p.record);
        traces.push(p.traces);
    }
    let panels = deltac_runs::figures::panels(&loaded, &records, &traces)
        .expect("panels")
        .expect("a figure");
    (rows, panels)
}

/// The series of `panel` with legend label `label`.
fn series<'a>(panel: &'a Panel, label: &str) -> &'a deltac_runs::plot::Series {
    panel
        .series
        .iter()
        .find(|s| s.label == label)
        .unwrap_or_else(|| panic!("no series {label:?} in panel {:?}", panel.title))
}

/// y of a curve at x by linear interpolation.
fn at(points: &[(f64, f64)], x: f64) -> f64 {
    let i = points
        .partition_point(|p| p.0 < x)
        .clamp(1, points.len() - 1);
    let ((x0, y0), (x1, y1)) = (points[i - 1], points[i]);
    y0 + (y1 - y0) * (x - x0) / (x1 - x0)
}

#[test]
fn every_run_file_has_a_test() {
    let mut names: Vec<String> = std::fs::read_dir(common::runs_dir())
        .expect("runs/ exists")
        .filter_map(|e| {
            let p = e.ok()?.path();
            let stem = p.file_stem()?.to_string_lossy().into_owned();
            (p.extension()? == "toml").then_some(stem)
        })
        .collect();
    names.sort();
    assert_eq!(
        names, TESTED,
        "runs/ and the tests in tests/runs.rs disagree"
    );
}

#[test]
fn fig_delta_v_z() {
    let rows = run_and_read("fig_delta_v_z");
    assert_eq!(rows.len(), 5, "five slopes");
    for r in &rows {
        // central_ratio = "max" resolves to the E-dS limit 2^{2/3} (eq:t_ta_max)
        assert!((num(r, "central_ratio") - EDS_LIMIT).abs() < CLOSED_FORM_TOL);
        assert!((num(r, "central_ratio_max") - EDS_LIMIT).abs() < CLOSED_FORM_TOL);
    }
}

#[test]
fn fig_y_v_z() {
    let rows = run_and_read("fig_y_v_z");
    for r in &rows {
        // E-dS seed at z_c = 0 is the linear threshold (3/5)(3π/2)^{2/3} ≈ 1.686
        assert!(rel(num(r, "seed"), eds_seed_z0()) < CLOSED_FORM_TOL);
    }
}

#[test]
fn fig_physical_cond_at_ta() {
    let (rows, panels) = run_with_panels("fig_physical_cond_at_ta");
    for r in &rows {
        // E-dS: 𝔛_ta = 3/(5 seed) (eq:cubic_ta with Ω_Λ = Ω_k = 0) and ζ = 0 (eq:zeta_gen)
        assert!(rel(num(r, "x_ta"), 0.6 / num(r, "seed")) < CLOSED_FORM_TOL);
        assert_eq!(num(r, "zeta"), 0.0);
    }
    assert_eq!(panels.len(), 3, "velocity, density, mass");
    let betas = ["7", "3", "1", "0.5", "0.1"];
    // the caption's "from top line to bottom line: β = 7, 3, 1, 0.5, 0.1" holds for 𝓋² (eq:v_def)
    // on its log axis …
    assert!(panels[0].y_label.contains("𝓋^{2}") && panels[0].log_y);
    for y in [0.2, 0.5, 0.8] {
        let v: Vec<f64> = betas
            .iter()
            .map(|b| at(&series(&panels[0], &format!("β = {b}")).points, y))
            .collect();
        assert!(
            v.windows(2).all(|w| w[0] > w[1] && w[1] > 0.0),
            "y = {y}: {v:?}"
        );
    }
    // … but the densities (mean 1 inside the sphere for every profile) cross: β = 7 is above
    // β = 0.1 at the centre and below it near the edge (errata)
    let steep = &series(&panels[1], "β = 7").points;
    let flat = &series(&panels[1], "β = 0.1").points;
    assert!(at(steep, 0.05) > at(flat, 0.05));
    assert!(at(steep, 0.95) < at(flat, 0.95));
}

#[test]
fn fig_ke_u_v_beta() {
    let rows = run_and_read("fig_ke_u_v_beta");
    assert_eq!(rows.len(), 18, "β and c are zipped, not multiplied");
    for r in &rows {
        let beta = num(r, "beta");
        // E-dS energy identity 𝒰_ta − 𝒦_ta = 5∫x⁴ shape dx (collapse::energy_identity)
        let lhs = num(r, "u_ta") - num(r, "k_ta");
        assert!(
            (lhs - power_law_moment(EDS_LIMIT, beta)).abs() < IDENTITY_TOL,
            "β = {beta}"
        );
        assert!(num(r, "k_ta") >= 0.0);
        let c = num(r, "concentration");
        assert!(
            rel(num(r, "u_vir"), nfw_potential_by_simpson(c)) < CLOSED_FORM_TOL,
            "c = {c}"
        );
    }
}

#[test]
fn fig_ke_u_v_beta_is_one_panel_with_two_x_axes() {
    // the paper's one panel: 𝒦_ta (solid) and 𝒰_ta (dotted) against β below, 𝒰_vir (dashed)
    // and 𝒰^Λ_vir (dot-dashed) against c on the top axis
    let (rows, panels) = run_with_panels("fig_ke_u_v_beta");
    assert_eq!(panels.len(), 1);
    let p = &panels[0];
    let top = p.top_x.as_ref().expect("a top axis");
    assert!(top.label.contains("concentration") && p.x_label.contains("β"));
    let want = [
        ("𝒦_{ta}", Dash::Solid, false, "k_ta", "beta"),
        ("𝒰_{ta}", Dash::Dotted, false, "u_ta", "beta"),
        (
            "𝒰_{vir}, against c (top axis)",
            Dash::Dashed,
            true,
            "u_vir",
            "concentration",
        ),
        (
            "𝒰^{Λ}_{vir}, against c (top axis)",
            Dash::DotDashed,
            true,
            "u_vir_lambda",
            "concentration",
        ),
    ];
    assert_eq!(p.series.len(), want.len());
    for (label, dash, on_top, y, x) in want {
        let s = series(p, label);
        assert_eq!((s.dash, s.top), (dash, on_top), "{label}");
        // every point of the run, at its own abscissa
        assert_eq!(s.points.len(), rows.len(), "{label}");
        for r in &rows {
            // results.csv writes shortest round-trip numbers: the same f64s
            let point = s.points.iter().find(|p| p.0 == num(r, x)).map(|p| p.1);
            assert_eq!(point, Some(num(r, y)), "{label} at {x} = {}", num(r, x));
        }
    }
}

#[test]
fn fig_delta_c_v_beta() {
    let rows = run_and_read("fig_delta_c_v_beta");
    assert_eq!(
        rows.len(),
        17 * 5,
        "4 NFW concentrations + 1 top-hat, per β"
    );
    for r in &rows {
        // eq:rvir_rta and eq:delta_c (E-dS), from the energies in the same row
        let ratio = 0.5 * num(r, "u_vir") / (num(r, "u_ta") - num(r, "k_ta"));
        assert!(rel(num(r, "radius_ratio"), ratio) < CLOSED_FORM_TOL);
        let dc = 18.0 * PI * PI * (0.5 / ratio).powi(3);
        assert!(rel(num(r, "delta_c"), dc) < CLOSED_FORM_TOL);
        // the standard E-dS top-hat: 18π² and 1/2
        assert!(rel(num(r, "delta_c_top_hat"), 18.0 * PI * PI) < CLOSED_FORM_TOL);
        assert!(rel(num(r, "radius_ratio_top_hat"), 0.5) < CLOSED_FORM_TOL);
    }
}

#[test]
fn fig_delta_c_v_beta_draws_delta_c_on_a_log_axis() {
    // Δ_c spans 9 (c = 20) to ~430 (uniform final sphere): the Δ_c panel is logarithmic, the
    // radius ratio linear
    let (_, panels) = run_with_panels("fig_delta_c_v_beta");
    assert_eq!(panels.len(), 2);
    assert!(!panels[0].log_y && panels[1].log_y);
    // the caption's styles: 𝒰_vir = 1 (the uniform final sphere) blue dotted, NFW solid, the
    // standard top-hat black dashed; four NFW lines, one each
    for p in &panels {
        let uniform = series(p, "final = top-hat");
        assert_eq!((uniform.dash, uniform.color), (Dash::Dotted, Some(0)));
        for c in [1, 5, 10, 20] {
            assert_eq!(
                series(p, &format!("final = nfw, c = {c}")).dash,
                Dash::Solid
            );
        }
        let th = series(p, "standard top-hat");
        assert_eq!((th.dash, th.color), (Dash::Dashed, None));
        assert_eq!(p.series.len(), 6);
    }
    let ys: Vec<f64> = panels[1]
        .series
        .iter()
        .flat_map(|s| s.points.iter().map(|p| p.1))
        .collect();
    let (lo, hi) = ys
        .iter()
        .fold((f64::MAX, 0.0_f64), |(a, b), &v| (a.min(v), b.max(v)));
    assert!(hi / lo > 20.0, "Δ_c spread {lo}..{hi}");
}

#[test]
fn fig_d_max_v_zc() {
    let rows = run_and_read("fig_d_max_v_zc");
    let mut previous = 0.0;
    for r in rows.iter().filter(|r| r["preset"] == "wmap7") {
        let max = num(r, "central_ratio_max");
        if num(r, "z_c") == 0.0 {
            assert!((max - LCDM_LIMIT_Z0).abs() < LCDM_LIMIT_TOL, "{max}");
        }
        // rises monotonically toward 2^{2/3} (issue 3)
        assert!(max > previous && max < EDS_LIMIT);
        previous = max;
    }
    for r in rows.iter().filter(|r| r["preset"] == "eds") {
        assert!((num(r, "central_ratio_max") - EDS_LIMIT).abs() < CLOSED_FORM_TOL);
    }
}

#[test]
fn fig_d_max_v_zc_draws_e_ds_dashed() {
    // the caption: ΛCDM solid, E-dS dashed; one line each over all 23 redshifts
    let (_, panels) = run_with_panels("fig_d_max_v_zc");
    assert_eq!(panels.len(), 1);
    for (label, dash) in [
        ("cosmology = wmap7", Dash::Solid),
        ("cosmology = eds", Dash::Dashed),
    ] {
        let s = series(&panels[0], label);
        assert_eq!((s.dash, s.points.len()), (dash, 23), "{label}");
    }
}

#[test]
fn fig_y_z_mapping_gen() {
    let rows = run_and_read("fig_y_z_mapping_gen");
    assert_eq!(rows.len(), 15);
    for r in &rows {
        // ζ = (Ω_Λ/Ω_m) 𝔛_ta³ (eq:zeta_gen)
        let zeta = 0.73 / 0.27 * num(r, "x_ta").powi(3);
        assert!(rel(num(r, "zeta"), zeta) < CLOSED_FORM_TOL);
        // 1.479 is below the limit at every z_c ≥ 0 (sec. results_gen)
        assert!(num(r, "central_ratio") < num(r, "central_ratio_max"));
    }
}

#[test]
fn fig_non_dim_energies() {
    let rows = run_and_read("fig_non_dim_energies");
    assert_eq!(
        rows.len(),
        21 * 5,
        "21 redshifts, six of them below 0.5, × five slopes"
    );
    for r in &rows {
        // flat ΛCDM energy identity: 𝒰 − 𝒦 + ζ𝒰^Λ = (5/3) 𝔛_ta seed · 5∫x⁴ shape dx
        let lhs = num(r, "u_ta") - num(r, "k_ta") + num(r, "zeta") * num(r, "u_ta_lambda");
        let rhs =
            5.0 / 3.0 * num(r, "x_ta") * num(r, "seed") * power_law_moment(1.479, num(r, "beta"));
        assert!((lhs - rhs).abs() < IDENTITY_TOL, "{lhs} vs {rhs}");
    }
}

#[test]
fn fig_results_gen() {
    let rows = run_and_read("fig_results_gen");
    assert_eq!(rows.len(), 14 * 5 * 3);
    for r in &rows {
        let (th, bn) = (num(r, "delta_c_top_hat"), num(r, "delta_c_bryan_norman"));
        assert!(
            rel(th, bn) < BRYAN_NORMAN_TOL,
            "top-hat {th} vs Bryan–Norman {bn}"
        );
        // concentrated halos (c ≥ 5) lie below the top-hat value (fig:results_gen)
        if num(r, "concentration") >= 5.0 {
            assert!(num(r, "delta_c") < th);
        }
    }
    // "lower than the top-hat case by a factor of a few to as much as about 10" (sec. results_gen)
    let lowest = rows
        .iter()
        .map(|r| num(r, "delta_c") / num(r, "delta_c_top_hat"))
        .fold(f64::INFINITY, f64::min);
    assert!(
        lowest < 0.2 && lowest > 0.05,
        "smallest Δ_c/Δ_c,top-hat = {lowest}"
    );
}

#[test]
fn fig_results_gen_line_styles_follow_the_caption() {
    // "The solid, dotted, and dashed lines correspond to c = 1, 5 and 10 … The solid black line
    // corresponds to the standard initial top-hat result."
    let (_, panels) = run_with_panels("fig_results_gen");
    assert_eq!(panels.len(), 2);
    for p in &panels {
        assert_eq!(p.series.len(), 3 * 5 + 1);
        for (c, dash) in [
            ("1", Dash::Solid),
            ("5", Dash::Dotted),
            ("10", Dash::Dashed),
        ] {
            assert_eq!(series(p, &format!("c = {c}, β = 3")).dash, dash, "c = {c}");
        }
        let top_hat = series(p, "standard top-hat");
        assert_eq!((top_hat.dash, top_hat.color), (Dash::Solid, None));
    }
}

/// Panel titles and the legend labels drawn in each (solid lines; the dashed local profiles
/// carry no label).
fn titles_and_labels(panels: &[Panel]) -> Vec<(String, Vec<String>)> {
    panels
        .iter()
        .map(|p| {
            let labels = p.series.iter().filter(|s| !s.label.is_empty());
            (p.title.clone(), labels.map(|s| s.label.clone()).collect())
        })
        .collect()
}

#[test]
fn fig_density_profiles_gen() {
    // the paper's top panels: M = 10^15, 10^13, 10^11 at z_c = 0, M_f = 10^-4 M and 10^-6 M
    let (rows, panels) = run_with_panels("fig_density_profiles_gen");
    assert_eq!(rows.len(), 6);
    for r in &rows {
        // peak profiles exceed the no-crossing limit (sec. results_realistic)
        assert!(num(r, "central_ratio") > num(r, "central_ratio_max"));
        // M_f = ratio · M
        let mf = num(r, "smoothing_mass_ratio") * num(r, "mass_msun_h");
        assert_eq!(num(r, "smoothing_mass_msun_h"), mf);
        assert_eq!(num(r, "z_c"), 0.0);
    }
    let masses: Vec<String> = ["10^{15}", "10^{13}", "10^{11}"]
        .iter()
        .map(|m| format!("M = {m}"))
        .collect();
    assert_eq!(
        titles_and_labels(&panels),
        vec![
            ("M_{f}/M = 10^{−4}".to_string(), masses.clone()),
            ("M_{f}/M = 10^{−6}".to_string(), masses)
        ]
    );
}

#[test]
fn fig_density_profiles_gen_lower() {
    // the paper's bottom panels: the 10^9 M⊙/h halo with M_f = 10^5 and 10^3 M⊙/h in one panel
    // each for z_c = 0 and z_c = 10
    let (rows, panels) = run_with_panels("fig_density_profiles_gen_lower");
    assert_eq!(rows.len(), 4);
    for r in &rows {
        assert_eq!(num(r, "mass_msun_h"), 1e9);
        assert!(num(r, "central_ratio") > num(r, "central_ratio_max"));
    }
    let smoothing = vec!["M_{f} = 10^{5}".to_string(), "M_{f} = 1000".to_string()];
    assert_eq!(
        titles_and_labels(&panels),
        vec![
            ("z_c = 0".to_string(), smoothing.clone()),
            ("z_c = 10".to_string(), smoothing)
        ]
    );
}

#[test]
fn fig_results_realistic() {
    let (rows, panels) = run_with_panels("fig_results_realistic");
    assert_eq!(
        rows.len(),
        5 * 12,
        "five zipped (M, M_f) pairs × twelve redshifts"
    );
    // to z_c = 10 as the paper, denser below z_c = 2 where the curves bend
    let mut z: Vec<f64> = rows.iter().map(|r| num(r, "z_c")).collect();
    z.sort_by(f64::total_cmp);
    z.dedup();
    assert_eq!(z.last(), Some(&10.0));
    assert!(z.iter().filter(|&&v| v <= 2.0).count() >= 7, "{z:?}");
    // five lines per panel and no top-hat line (the paper leaves it out)
    for p in &panels {
        assert_eq!(p.series.len(), 5, "{}", p.y_label);
        assert!(p.series.iter().all(|s| s.label != "standard top-hat"));
        assert!(p.series.iter().all(|s| s.points.len() == 12));
    }
    for r in &rows {
        assert_eq!(
            r["method"], "shells",
            "the run file asks for the shell code"
        );
        // the shell code against the energy identity, its exact answer: at the tests'
        // reduced resolution (300 shells) the +2/N bias of the mass bins is ~7e-3
        let off = num(r, "delta_c") / num(r, "delta_c_identity") - 1.0;
        assert!(
            off.abs() < REDUCED_IDENTITY_TOL,
            "Δ_c/Δ_c,identity − 1 = {off:e}"
        );
        assert_eq!(
            num(r, "shells"),
            common::TEST_SHELLS.parse::<f64>().unwrap()
        );
        assert!(num(r, "energy_error") < REDUCED_ENERGY_TOL);
        let flagged = r["energy_ok"] == "no";
        assert_eq!(flagged, num(r, "energy_error") > num(r, "energy_tolerance"));
        // "Δ_c is typically smaller by a factor of a few" than the top-hat (sec. results_realistic)
        let ratio = num(r, "delta_c") / num(r, "delta_c_top_hat");
        assert!(ratio > 0.1 && ratio < 1.0, "Δ_c/Δ_c,top-hat = {ratio}");
    }
}

/// Γ = f_Δ/f_178 of Watson et al. (2013, MNRAS 433, 1230), sec. 4, their fit of the SO mass
/// function's dependence on Δ (relative to the mean density):
/// Γ(Δ, σ, z) = C(Δ) (Δ/178)^{d(z)} exp[p (1 − Δ/178)/σ^q], C(Δ) = exp[0.023 (Δ/178 − 1)],
/// d(z) = −0.456 Ω_m(z) − 0.139, p = 0.072, q = 2.130. Written here from the paper, with
/// Ω_m(z) of a flat cosmology in closed form.
fn watson_gamma(delta_mean: f64, sigma: f64, z: f64, omega_m: f64) -> f64 {
    let a3 = (1.0 + z).powi(3);
    let om_z = omega_m * a3 / (omega_m * a3 + 1.0 - omega_m);
    let x = delta_mean / 178.0;
    let c = (0.023 * (x - 1.0)).exp();
    let d = -0.456 * om_z - 0.139;
    c * x.powf(d) * (0.072 * (1.0 - x) / sigma.powf(2.130)).exp()
}

/// The fit above against the figure's stored curves: both use the same σ(M), so they agree
/// to rounding of the exponentials.
const WATSON_TOL: f64 = 1e-12;

#[test]
fn fig_mass_func() {
    let (rows, panels) = run_with_panels("fig_mass_func");
    assert_eq!(rows.len(), 3 * 5, "z_c = 0, 1, 3 × five slopes");
    let titles: Vec<&str> = panels.iter().map(|p| p.title.as_str()).collect();
    assert_eq!(titles, ["z_c = 0", "z_c = 1", "z_c = 3"]);
    let om = 0.27;
    let c = cosmo::Cosmology::wmap7();
    assert_eq!(c.omega_m(), om);
    let spectrum = peaks::EisensteinHu::new(&c, peaks::EhForm::Wiggles).unwrap();
    for (p, z) in panels.iter().zip([0.0, 1.0, 3.0]) {
        assert!(p.log_y && p.log_x);
        let growth = c.growth(1.0 / (1.0 + z)).unwrap() / c.growth(1.0).unwrap();
        let a3 = (1.0_f64 + z).powi(3);
        let om_z = om * a3 / (om * a3 + 1.0 - om);
        let mut max_ours: f64 = 0.0;
        let mut min_misread = f64::MAX;
        for r in rows.iter().filter(|r| num(r, "z_c") == z) {
            let beta = num(r, "beta");
            let dc = num(r, "delta_c");
            // Δ relative to the mean = Δ_crit / Ω_m(z)
            assert!(rel(num(r, "delta_c_mean"), dc / om_z) < CLOSED_FORM_TOL);
            let ours = series(p, &format!("β = {beta}"));
            let misread = p
                .series
                .iter()
                .find(|s| s.faint && s.color == ours.color && !s.points.is_empty())
                .expect("the critical-as-mean comparison curve");
            for (k, &(m, g)) in ours.points.iter().enumerate() {
                let sigma = peaks::sigma_top_hat_mass(&spectrum, &c, m).unwrap() * growth;
                let want = watson_gamma(dc / om_z, sigma, z, om);
                assert!(
                    rel(g, want) < WATSON_TOL,
                    "z = {z}, β = {beta}, M = {m:e}: {g} vs {want}"
                );
                let wrong = watson_gamma(dc, sigma, z, om);
                assert!(rel(misread.points[k].1, wrong) < WATSON_TOL);
                max_ours = max_ours.max(g);
                min_misread = min_misread.min(misread.points[k].1);
            }
        }
        if z == 0.0 {
            // errata: the correct conversion enhances by at most ~1.5 today; Δ_c(critical) read
            // as Δ_mean gives at least 1.4 at every mass (the abstract's "factor of a few")
            assert!(max_ours < 1.5, "{max_ours}");
            assert!(min_misread > 1.4, "{min_misread}");
        }
        if z == 3.0 {
            // "reaches ~30 at z = 3 for β = 0.1 at 10^15 M⊙/h" (issue 11)
            let top = series(p, "β = 0.1").points.last().copied().unwrap();
            assert_eq!(top.0, 1e15);
            assert!(top.1 > 20.0 && top.1 < 40.0, "{}", top.1);
        }
    }
}

#[test]
fn fig_nu_theta() {
    let rows = run_and_read("fig_nu_theta");
    assert_eq!(rows.len(), 4 * 13);
    for r in &rows {
        // the peak-number mean above a threshold is above it (issue 4)
        assert!(num(r, "nu_mean") >= num(r, "nu_threshold"));
        assert!(num(r, "nu_sigma") > 0.0 && num(r, "theta_sigma") > 0.0);
        let g = num(r, "gamma");
        assert!(g > 0.0 && g < 1.0);
    }
}

#[test]
fn fig_example() {
    let rows = run_and_read("fig_example");
    assert_eq!(rows.len(), 1);
    let r = &rows[0];
    assert_eq!(r["method"], "shells");
    assert!(num(r, "energy_error") < SHELL_ENERGY_TOL);
    assert!(
        num(r, "crossings") > 0.0,
        "a peak profile crosses before turn-around"
    );
}

#[test]
fn tab_mf_stuff() {
    // tab:mf_stuff of the paper: (M_f, r_*, γ, σ_0), transcribed in data/.
    let table = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../data/tab_mf_stuff_paper.csv"
    );
    let paper: Vec<Vec<f64>> = std::fs::read_to_string(table)
        .unwrap()
        .lines()
        .filter(|l| !l.starts_with('#'))
        .map(|l| l.split(',').map(|f| f.trim().parse().unwrap()).collect())
        .collect();
    let rows = run_and_read("tab_mf_stuff");
    assert_eq!(rows.len(), paper.len());
    for (r, p) in rows.iter().zip(&paper) {
        let (mf, r_star, gamma, sigma0) = (p[0], p[1], p[2], p[3]);
        assert_eq!(num(r, "smoothing_mass_msun_h"), mf);
        for (col, paper) in [("r_star", r_star), ("gamma", gamma), ("sigma0", sigma0)] {
            assert!(
                rel(num(r, col), paper) < MF_TABLE_TOL,
                "M_f = {mf:e}: {col} = {} vs paper {paper}",
                num(r, col)
            );
        }
    }
}

#[test]
fn tab_nu_table() {
    let rows = run_and_read("tab_nu_table");
    assert_eq!(rows.len(), 8 * 4 * 3);
    // ν rises with z_c at fixed (M, M_f/M): earlier collapse needs a higher peak (App. B).
    for m in [1e15, 1e13, 1e11, 1e9] {
        for q in [1e-4, 1e-5, 1e-6] {
            let nus: Vec<f64> = rows
                .iter()
                .filter(|r| num(r, "mass_msun_h") == m && num(r, "smoothing_mass_ratio") == q)
                .map(|r| num(r, "nu"))
                .collect();
            assert_eq!(nus.len(), 8);
            assert!(
                nus.windows(2).all(|w| w[1] > w[0]),
                "M = {m:e}, M_f/M = {q:e}: {nus:?}"
            );
        }
    }
}

#[test]
fn quickstart() {
    let rows = run_and_read("quickstart");
    assert_eq!(rows.len(), 10 * 3 * 2);
    for r in &rows {
        assert_eq!(
            r["method"], "analytic",
            "1.479 is below the no-crossing limit"
        );
        let (th, bn) = (num(r, "delta_c_top_hat"), num(r, "delta_c_bryan_norman"));
        assert!(rel(th, bn) < BRYAN_NORMAN_TOL);
        if num(r, "z_c") == 0.0 {
            // ≈ 100 today for (0.27, 0.73) (issue 3)
            assert!((th - TOP_HAT_TODAY).abs() < TOP_HAT_TODAY_TOL, "{th}");
        }
    }
}

/// The domain of the self-consistent realistic halo (issue 19): R_vir/R_ta and c at the
/// halo's own Δ_c against M for six redshifts. Every point's c_200c is the diemer19 relation's
/// (checked against an independent NFW conversion in `crates/deltac/tests/halo.rs`); here the
/// figure's claims: inside R_ta today from 3·10¹³ M_⊙/h up only, at z = 1 from 10¹² up, and
/// `inside_turnaround` saying R_vir/R_ta ≤ 1 exactly.
#[test]
fn fig_realistic_domain() {
    let (rows, panels) = run_with_panels("fig_realistic_domain");
    assert_eq!(panels.len(), 2);
    // the domain figure draws every halo, inside or not: six redshift lines per panel
    for p in &panels {
        assert_eq!(p.series.len(), 6, "{}", p.y_label);
    }
    assert_eq!(
        rows.len(),
        panels[0]
            .series
            .iter()
            .map(|s| s.points.len())
            .sum::<usize>()
    );
    for r in &rows {
        let inside = num(r, "radius_ratio") <= 1.0;
        assert_eq!(r["inside_turnaround"] == "yes", inside, "{r:?}");
        let (z, m) = (num(r, "z_c"), num(r, "mass_msun_h"));
        if z == 0.0 {
            assert_eq!(inside, m > 3e13, "z = 0, M = {m:e}");
        }
        if z == 1.0 {
            assert_eq!(inside, m >= 1e12, "z = 1, M = {m:e}");
        }
        // the halo's concentration is above its c_200c: Δ_c < 200 here
        assert!(
            num(r, "delta_c") < 200.0
                && num(r, "halo_concentration") > num(r, "concentration_200c")
        );
    }
}

/// Planck 2018 Δ_c(M) of self-consistent realistic halos at z = 0, 1, 3 (issue 19): halos
/// beyond their turn-around radius are in results.csv but left out of the figure's lines,
/// and every drawn Δ_c is below the top-hat's at its z ("a factor of a few", sec.
/// results_realistic).
#[test]
fn fig_realistic_planck18() {
    let (rows, panels) = run_with_panels("fig_realistic_planck18");
    let inside: Vec<_> = rows
        .iter()
        .filter(|r| r["inside_turnaround"] == "yes")
        .collect();
    assert!(inside.len() < rows.len(), "some halos lie beyond R_ta");
    for p in &panels {
        assert_eq!(
            p.series.len(),
            3,
            "three redshifts, no top-hat line: {}",
            p.y_label
        );
        let drawn: usize = p.series.iter().map(|s| s.points.len()).sum();
        assert_eq!(drawn, inside.len(), "only halos inside R_ta are drawn");
    }
    for r in inside {
        let ratio = num(r, "delta_c") / num(r, "delta_c_top_hat");
        assert!(ratio > 0.05 && ratio < 1.0, "Δ_c/Δ_c,top-hat = {ratio}");
        assert_eq!(r["method"], "energy");
    }
}

/// The mass function with realistic halos' own Δ_c (issue 19, beyond the paper): Watson et
/// al.'s f_Δ/f_178 at each halo's mass, in the calibrated column only where Δ_c/Ω_m(z) is in
/// their 100–1600 and in the extrapolated one otherwise, none for halos beyond R_ta. Each
/// value is inverted through Watson et al.'s eqs. 13–15 for the σ(M, z) it used,
/// σ^q = p(1 − Δ/178)/ln(Γ/[C(Δ)(Δ/178)^d]): that σ must be positive and fall with M at each
/// z_c, as the top-hat σ(M) does.
#[test]
fn fig_mass_func_realistic() {
    let (rows, panels) = run_with_panels("fig_mass_func_realistic");
    assert_eq!(panels.len(), 1);
    let mut by_z: HashMap<String, Vec<(f64, f64)>> = HashMap::new();
    for r in &rows {
        let calibrated = r["mass_function_ratio"].parse::<f64>().ok();
        let extrapolated = r["mass_function_ratio_extrapolated"].parse::<f64>().ok();
        if r["inside_turnaround"] == "no" {
            assert!(calibrated.is_none() && extrapolated.is_none(), "{r:?}");
            continue;
        }
        let delta = num(r, "delta_c_mean");
        let in_range = (100.0..=1600.0).contains(&delta);
        assert_eq!(calibrated.is_some(), in_range, "Δ_mean = {delta}");
        assert_eq!(extrapolated.is_some(), !in_range, "Δ_mean = {delta}");
        let ratio = calibrated.or(extrapolated).unwrap();
        let x = delta / 178.0;
        let omega_m_z = num(r, "delta_c") / delta;
        let prefactor = (0.023 * (x - 1.0)).exp() * x.powf(-0.456 * omega_m_z - 0.139);
        let sigma = (0.072 * (1.0 - x) / (ratio / prefactor).ln()).powf(1.0 / 2.130);
        assert!(sigma > 0.0 && sigma.is_finite(), "σ = {sigma}: {r:?}");
        by_z.entry(r["z_c"].clone())
            .or_default()
            .push((num(r, "mass_msun_h"), sigma));
    }
    assert_eq!(by_z.len(), 3, "z = 0, 1, 3");
    for (z, mut s) in by_z {
        s.sort_by(|a, b| a.0.total_cmp(&b.0));
        assert!(s.windows(2).all(|w| w[1].1 < w[0].1), "z = {z}: σ(M) {s:?}");
    }
}
