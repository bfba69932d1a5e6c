//! How a run's swept columns become labelled, styled lines: flat column names, axis labels,
//! the columns that vary, the groups of records that form one line, and their colours and
//! dash patterns. Shared by every figure kind (`figures`, `curves`).

use crate::output::Record;
use crate::plot::Dash;
use crate::resolve::Loaded;
use crate::schema::LineStyle;
use crate::sweep;

/// Flat column of a dotted run-file key.
pub fn flat_name(dotted: &str) -> String {
    match dotted {
        "cosmology.preset" => "preset".into(),
        "collapse.seed" => "seed_method".into(),
        "collapse.method" => "method_requested".into(),
        "initial.profile" => "initial_profile".into(),
        "initial.file" => "initial_file".into(),
        "final.profile" => "final_profile".into(),
        "final.file" => "final_file".into(),
        "shells.count" => "shell_count".into(),
        "shells.steps" => "step_scheme".into(),
        "shells.start" => "start_rule".into(),
        "shells.safety" => "safety_dyn".into(),
        other => other.rsplit('.').next().unwrap_or(other).to_string(),
    }
}

/// Axis label (with units) of a column, in [`markup`](crate::markup).
pub fn axis_label(col: &str) -> String {
    match col {
        "z_c" => "collapse redshift z_{c}".into(),
        "beta" => "initial slope β".into(),
        "concentration" => "concentration c".into(),
        "mass_msun_h" => "halo mass M [M_{⊙}/h]".into(),
        "smoothing_mass_msun_h" => "smoothing mass M_{f} [M_{⊙}/h]".into(),
        "smoothing_mass_ratio" => "M_{f} / M".into(),
        "central_ratio" => "δ̄_{i}(0) / δ̄_{i}(R_{i})".into(),
        "central_ratio_max" => "(δ̄_{i}(0) / δ̄_{i}(R_{i}))_{max}".into(),
        "radius_ratio" => "R_{vir} / R_{ta}".into(),
        "delta_c" => "Δ_{c} (relative to critical)".into(),
        "delta_c_mean" => "Δ_{c} (relative to mean matter)".into(),
        "delta_c_identity" => "Δ_{c} of the energy identity".into(),
        "binding" => "B = 𝒰_{ta} − 𝒦_{ta} + ζ𝒰^{Λ}_{ta}".into(),
        "mass_function_ratio" | "mass_function_ratio_extrapolated" => {
            "f_{Δ} / f_{178} (Watson et al. 2013)".into()
        }
        "halo_concentration" => "NFW c at the halo's own Δ_{c}".into(),
        "concentration_200c" => "c_{200c}".into(),
        "mass_200c_msun_h" => "M_{200c} [M_{⊙}/h]".into(),
        "u_ta" => "𝒰_{ta} [uniform sphere]".into(),
        "k_ta" => "𝒦_{ta} [uniform sphere]".into(),
        "u_ta_lambda" => "𝒰^{Λ}_{ta} [uniform sphere]".into(),
        "u_vir" => "𝒰_{vir} [uniform sphere]".into(),
        "u_vir_lambda" => "𝒰^{Λ}_{vir} [uniform sphere]".into(),
        "sigma0" => "σ_{0}".into(),
        "gamma" => "γ".into(),
        "r_star" => "r_{∗} [Mpc/h]".into(),
        "nu" => "peak height ν".into(),
        "theta" => "θ".into(),
        "seed" => "seed δ̄_{i}(R_{i})/a_{i}".into(),
        "nu_mean" => "mean peak height ν".into(),
        "theta_mean" => "mean θ".into(),
        // a column without a label of its own: its name, underscores literal
        other => crate::markup::escape(other),
    }
}

pub(crate) fn short(col: &str) -> &str {
    match col {
        "beta" => "β",
        "concentration" => "c",
        "mass_msun_h" => "M",
        "smoothing_mass_msun_h" => "M_{f}",
        "smoothing_mass_ratio" => "M_{f}/M",
        "central_ratio" => "δ̄(0)/δ̄(R)",
        "preset" => "cosmology",
        "final_profile" => "final",
        "initial_profile" => "initial",
        "k_ta" => "𝒦_{ta}",
        "u_ta" => "𝒰_{ta}",
        "u_ta_lambda" => "𝒰^{Λ}_{ta}",
        "u_vir" => "𝒰_{vir}",
        "u_vir_lambda" => "𝒰^{Λ}_{vir}",
        "mass_function_ratio" => "Δ in Watson et al.'s range",
        "mass_function_ratio_extrapolated" => "Δ outside it (extrapolated)",
        other => other,
    }
}

/// The swept columns that still vary across the run's records, in sweep order, with
/// `output.color_by` moved last (the last column sets the colours).
pub fn varying(loaded: &Loaded, records: &[Record]) -> Vec<String> {
    let mut cols: Vec<String> = Vec::new();
    for (dotted, _) in sweep::swept_keys(&loaded.run) {
        let col = flat_name(dotted);
        let first = records.first().map(|r| r.get(&col).csv());
        if records.iter().any(|r| Some(r.get(&col).csv()) != first) && !cols.contains(&col) {
            cols.push(col);
        }
    }
    if let Some(c) = &loaded.run.output.color_by
        && let Some(i) = cols.iter().position(|x| x == c)
    {
        let c = cols.remove(i);
        cols.push(c);
    }
    cols
}

/// The varying columns other than `x` and the columns zipped with it that `x` determines:
/// one line each. A partner zipped with x that takes several values at one x (pairs such as
/// (z_c, M) listed for several z_c) still sets the lines.
pub(crate) fn others_than(loaded: &Loaded, records: &[Record], x: &str) -> Vec<String> {
    let determined = |c: &String| {
        let mut seen: Vec<(String, String)> = Vec::new();
        records.iter().all(|r| {
            let (xv, cv) = (r.get(x).csv(), r.get(c).csv());
            match seen.iter().find(|(k, _)| *k == xv) {
                Some((_, v)) => *v == cv,
                None => {
                    seen.push((xv, cv));
                    true
                }
            }
        })
    };
    let partners: Vec<String> = zipped_groups(loaded)
        .into_iter()
        .filter(|g| g.iter().any(|c| c == x))
        .flatten()
        .filter(determined)
        .collect();
    varying(loaded, records)
        .into_iter()
        .filter(|c| c != x && !partners.contains(c))
        .collect()
}

/// A value for a legend or panel title, in [`markup`](crate::markup): a number plain when
/// moderate, else as a power of ten (10^{15}, 2.5·10^{-3}); text verbatim.
pub(crate) fn pretty(v: &crate::output::Scalar) -> String {
    match v {
        crate::output::Scalar::Num(x) if *x != 0.0 && (x.abs() >= 1e4 || x.abs() < 1e-2) => {
            power_of_ten(*x)
        }
        crate::output::Scalar::Num(x) => format!("{x}"),
        other => crate::markup::escape(&other.csv()),
    }
}

/// `x` as m·10^{e} in markup (just 10^{e} when m = 1), m with the digits `{:e}` gives, a
/// negative exponent with a minus sign (−).
pub fn power_of_ten(x: f64) -> String {
    let s = format!("{x:e}").replace('-', "−");
    let (m, e) = s.split_once('e').unwrap_or((&s, "0"));
    match m {
        "1" => format!("10^{{{e}}}"),
        "−1" => format!("−10^{{{e}}}"),
        m => format!("{m}·10^{{{e}}}"),
    }
}

/// The `[sweep] zip` groups as flat column names: zipped columns share one line style.
fn zipped_groups(loaded: &Loaded) -> Vec<Vec<String>> {
    loaded
        .run
        .sweep
        .iter()
        .flat_map(|s| &s.zip)
        .map(|group| group.iter().map(|k| flat_name(k)).collect())
        .collect()
}

/// Groups of records sharing the values of `keys`, in first-appearance order, with a label
/// and the value index of each key that sets the style (zipped followers excluded).
pub(crate) fn groups<'a>(
    loaded: &Loaded,
    records: &'a [Record],
    keys: &[String],
) -> Vec<(String, Vec<usize>, Vec<&'a Record>)> {
    let zips = zipped_groups(loaded);
    // the style value of key i: its own value, or the joint value of its zip group (led by
    // its first member; the others are skipped)
    let style_value = |i: usize, values: &[String]| -> Option<String> {
        match zips.iter().find(|g| g.contains(&keys[i])) {
            Some(g) if g[0] != keys[i] && keys.contains(&g[0]) => None,
            Some(g) => Some(
                keys.iter()
                    .zip(values)
                    .filter(|(k, _)| g.contains(k))
                    .map(|(_, v)| v.as_str())
                    .collect::<Vec<_>>()
                    .join("|"),
            ),
            None => Some(values[i].clone()),
        }
    };
    let mut out: Vec<(String, Vec<usize>, Vec<&Record>)> = Vec::new();
    let mut seen: Vec<Vec<String>> = vec![Vec::new(); keys.len()];
    for r in records {
        let values: Vec<String> = keys.iter().map(|k| pretty(r.get(k))).collect();
        let label = keys
            .iter()
            .zip(&values)
            .filter(|(_, v)| !v.is_empty())
            .map(|(k, v)| format!("{} = {v}", short(k)))
            .collect::<Vec<_>>()
            .join(", ");
        let idx: Vec<usize> = (0..keys.len())
            .filter_map(|i| {
                let v = style_value(i, &values)?;
                let s = &mut seen[i];
                Some(match s.iter().position(|x| *x == v) {
                    Some(n) => n,
                    None => {
                        s.push(v);
                        s.len() - 1
                    }
                })
            })
            .collect();
        match out.iter_mut().find(|g| g.0 == label) {
            Some(g) => g.2.push(r),
            None => out.push((label, idx, vec![r])),
        }
    }
    out
}

/// The pattern a run file names.
pub(crate) fn dash_of(l: LineStyle) -> Dash {
    match l {
        LineStyle::Solid => Dash::Solid,
        LineStyle::Dashed => Dash::Dashed,
        LineStyle::Dotted => Dash::Dotted,
        LineStyle::DotDashed => Dash::DotDashed,
        LineStyle::DotDotDotDashed => Dash::DotDotDotDashed,
    }
}

/// `output.dashes` as patterns (empty when absent).
pub(crate) fn dashes(loaded: &Loaded) -> Vec<Dash> {
    loaded
        .run
        .output
        .dashes
        .iter()
        .flatten()
        .map(|l| dash_of(*l))
        .collect()
}

/// Colour and pattern of a line from the value indices of its style keys: the last key sets
/// the colour, the first the pattern (from `dashes` when given, which also dash a lone key).
pub(crate) fn style(idx: &[usize], dashes: &[Dash]) -> (Option<usize>, Dash) {
    const DASHES: [Dash; 3] = [Dash::Solid, Dash::Dashed, Dash::Dotted];
    let pick = |i: usize| {
        if dashes.is_empty() {
            DASHES[i % 3]
        } else {
            dashes[i % dashes.len()]
        }
    };
    match idx {
        [] => (Some(0), dashes.first().copied().unwrap_or_default()),
        [one] => (
            Some(*one),
            if dashes.is_empty() {
                Dash::Solid
            } else {
                pick(*one)
            },
        ),
        [first, rest @ ..] => {
            let colour = rest.iter().fold(0, |acc, &i| acc * 7 + i);
            (Some(colour), pick(*first))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::output::Scalar;

    #[test]
    fn legend_values_beyond_1e4_or_below_1e_2_read_as_powers_of_ten() {
        assert_eq!(pretty(&Scalar::num(1e15)), "10^{15}");
        assert_eq!(pretty(&Scalar::num(2.5e-3)), "2.5·10^{−3}");
        assert_eq!(pretty(&Scalar::num(-1e-4)), "−10^{−4}");
        assert_eq!(pretty(&Scalar::num(1000.0)), "1000");
        assert_eq!(pretty(&Scalar::num(0.5)), "0.5");
        // text is escaped: an underscore in a value is no subscript
        assert_eq!(crate::markup::plain(&pretty(&Scalar::text("a_b"))), "a_b");
    }
}
