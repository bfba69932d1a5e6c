//! The run-file reference: one entry per row of `docs/cli.md`'s tables of run-file keys
//! ([`KEYS`], by [`SECTIONS`]) and of their ranges ([`RANGES`]), rendered as markdown by
//! [`markdown`] and [`ranges_markdown`]. The tables in `docs/cli.md` are these, regenerated
//! with `DELTAC_BLESS=1 cargo test -p deltac-runs keys`; the tests hold the documentation to
//! this module, and this module to the fields serde accepts in `schema` (no second list of
//! them), so the reference cannot drift from the run files it describes.

/// A section of a run file, in the order the key table lists them.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Section {
    /// The TOML table's name, without brackets (`cosmology`, `final`, …).
    pub name: &'static str,
    /// What the section applies to, shown after its name (`(stage virial)`), or empty.
    pub note: &'static str,
}

/// One row of the key table: one key, or keys documented together.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Key {
    /// The section ([`Section::name`]) the keys belong to.
    pub section: &'static str,
    /// The key name(s) as the table shows them, in markdown (`` `a`, `b` `` or
    /// `` `a` / `b` ``): every backticked name is a key of `section` ([`Key::names`]).
    pub keys: &'static str,
    /// The "type, default" cell, in markdown.
    pub type_default: &'static str,
    /// The "meaning, allowed" cell, in markdown.
    pub meaning: &'static str,
}

impl Key {
    /// The keys of this row: its backticked names.
    pub fn names(&self) -> Vec<&'static str> {
        backticked(self.keys)
    }
}

/// One row of the ranges table: the range a key's numbers (or files) must be in, and why.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Range {
    /// The keys as the table shows them, in markdown: backticked dotted keys
    /// (`` `shells.safety` ``), where a name without a section (`` `safety_dyn` ``) is of
    /// the section of the name before it ([`Range::names`]).
    pub keys: &'static str,
    /// The "allowed" cell, in markdown.
    pub allowed: &'static str,
    /// The "why" cell, in markdown (may be empty).
    pub why: &'static str,
}

impl Range {
    /// The dotted keys of this row (`shells.safety`, `shells.safety_dyn`, …).
    pub fn names(&self) -> Vec<String> {
        let mut section = "";
        backticked(self.keys)
            .into_iter()
            .map(|name| match name.split_once('.') {
                Some((s, _)) => {
                    section = s;
                    name.to_string()
                }
                None => format!("{section}.{name}"),
            })
            .collect()
    }
}

/// The sections of a run file, in the key table's order.
pub static SECTIONS: &[Section] = &[
    Section {
        name: "cosmology",
        note: "",
    },
    Section {
        name: "collapse",
        note: "",
    },
    Section {
        name: "initial",
        note: "",
    },
    Section {
        name: "final",
        note: "(stage virial)",
    },
    Section {
        name: "shells",
        note: "(method shells/auto)",
    },
    Section {
        name: "sweep",
        note: "",
    },
    Section {
        name: "output",
        note: "(never swept)",
    },
];

/// Every row of the key table, section by section in [`SECTIONS`]' order.
pub static KEYS: &[Key] = &[
    Key {
        section: "cosmology",
        keys: "`preset`",
        type_default: "`\"eds\"` \\| `\"wmap7\"` \\| `\"planck18\"`, `\"wmap7\"`",
        meaning: "starting parameters (wmap7 = the paper's 0.27/0.73, h 0.7, Ω_b 0.046, σ8 \
            0.81, n_s 0.97)",
    },
    Key {
        section: "cosmology",
        keys: "`omega_m`, `omega_lambda`, `h`, `omega_b`, `sigma8`, `n_s`",
        type_default: "numbers, the preset's",
        meaning: "override the preset (ranges below); changing Ω_m alone keeps the preset's \
            Ω_b/Ω_m; Ω_k = 1 − Ω_m − Ω_Λ",
    },
    Key {
        section: "collapse",
        keys: "`z_c`",
        type_default: "number, 0",
        meaning: "collapse redshift, ≥ 0",
    },
    Key {
        section: "collapse",
        keys: "`seed`",
        type_default: "`\"exact\"` \\| `\"fit\"`, `\"exact\"`",
        meaning: "δ̄_i(R_i)/a_i from 2𝓘(0, 𝔛_ta, d) = H₀t(a_c), or eq:fitting_di_ai (flat \
            only); also the ν solve's seed for peaks",
    },
    Key {
        section: "collapse",
        keys: "`method`",
        type_default: "`\"auto\"` \\| `\"energy\"` \\| `\"analytic\"` \\| `\"shells\"`, \
            `\"auto\"`",
        meaning: "energy: Δ_c, R_vir/R_ta and B from the energy identity alone, for every \
            profile (no 𝒰_ta/𝒦_ta). auto: Δ_c from the identity too; 𝒰_ta, 𝒦_ta from the \
            analytic mapping where δ̄_i(0)/δ̄_i(R_i) ≤ the no-crossing limit at z_c, and at \
            `stage = \"turnaround\"` from the shell code where shells cross (the `method` \
            column says which solver split B). analytic, shells: Δ_c from that solver's own \
            energies, with the identity's `delta_c_identity` beside it",
    },
    Key {
        section: "collapse",
        keys: "`stage`",
        type_default: "`\"spectrum\"` \\| `\"profile\"` \\| `\"turnaround\"` \\| \
            `\"virial\"`, `\"virial\"`",
        meaning: "how far a point goes: spectral moments only (peaks), + profile/seed/limit \
            (+ ν, θ), + turn-around energies, + R_vir/R_ta and Δ_c",
    },
    Key {
        section: "initial",
        keys: "`profile`",
        type_default: "`\"power-law\"` \\| `\"top-hat\"` \\| `\"peak\"` \\| `\"table\"`, \
            required",
        meaning: "initial profile family",
    },
    Key {
        section: "initial",
        keys: "`beta`",
        type_default: "number, required for power law",
        meaning: "slope β > 0 (eq:initial_density_profile)",
    },
    Key {
        section: "initial",
        keys: "`central_ratio`",
        type_default: "number or `\"max\"`, `\"max\"`",
        meaning: "δ̄_i(0)/δ̄_i(R_i) ≥ 1, ≤ 100 where the shell code may run; `\"max\"` = the \
            no-crossing limit at that z_c",
    },
    Key {
        section: "initial",
        keys: "`mass_msun_h`",
        type_default: "number",
        meaning: "halo mass M in M⊙/h (peaks; not needed at stage spectrum)",
    },
    Key {
        section: "initial",
        keys: "`smoothing_mass_msun_h` / `smoothing_mass_ratio`",
        type_default: "number (one of them)",
        meaning: "M_f in M⊙/h, or M_f/M in [10⁻¹⁰, 1)",
    },
    Key {
        section: "initial",
        keys: "`power_spectrum`",
        type_default: "`\"eisenstein-hu\"` \\| `\"eisenstein-hu-no-wiggle\"` \\| `\"bbks\"` \
            \\| file, `\"eisenstein-hu\"`",
        meaning: "linear P(k); a file (two columns k [h/Mpc], P [(Mpc/h)³], `#` comments) is \
            renormalised to the cosmology's σ8",
    },
    Key {
        section: "initial",
        keys: "`k_max_h_mpc`",
        type_default: "number, none",
        meaning: "every k integral stops here (the paper's tables need 1000); σ8 is \
            normalised over k ≤ k_max only, so the cut is meant to remove small-scale power \
            (at 1000 h/Mpc it changes σ8² by < 1e-9); a cut removing > 1% of σ8² is refused",
    },
    Key {
        section: "initial",
        keys: "`growth`",
        type_default: "`\"carroll-press-turner\"` \\| `\"exact\"`, `\"carroll-press-turner\"`",
        meaning: "growth factor of the ν solve (the paper's is the CPT fit)",
    },
    Key {
        section: "initial",
        keys: "`file`",
        type_default: "file",
        meaning: "CSV (x, shape) for `profile = \"table\"`",
    },
    Key {
        section: "final",
        keys: "`profile`",
        type_default: "`\"nfw\"` \\| `\"top-hat\"` \\| `\"einasto\"` \\| `\"hernquist\"` \\| \
            `\"table\"`, required",
        meaning: "virialized profile",
    },
    Key {
        section: "final",
        keys: "`concentration`",
        type_default: "number, or `\"diemer19\"` \\| `\"duffy08\"`",
        meaning: "0 < c ≤ 100 (NFW, Einasto, Hernquist); a relation's name (NFW of a peak \
            only): the self-consistent c at the halo's own Δ_c whose c_200c is the \
            relation's c_200c(M_200c, z_c) (see \"Realistic halos\"; a (M, z_c) without one \
            ≤ 100 is an error naming it)",
    },
    Key {
        section: "final",
        keys: "`alpha`",
        type_default: "number",
        meaning: "Einasto 0.05 ≤ α ≤ 1",
    },
    Key {
        section: "final",
        keys: "`file`",
        type_default: "file",
        meaning: "CSV (w, density) for `profile = \"table\"`",
    },
    Key {
        section: "shells",
        keys: "`count`",
        type_default: "integer, 10000",
        meaning: "N_shells ≥ 2",
    },
    Key {
        section: "shells",
        keys: "`safety`",
        type_default: "number, 1e-4",
        meaning: "c_dyn = c_v = c_a, in [10⁻⁷, 0.1]",
    },
    Key {
        section: "shells",
        keys: "`safety_dyn`, `safety_v`, `safety_a`",
        type_default: "numbers, `safety`",
        meaning: "each apart",
    },
    Key {
        section: "shells",
        keys: "`inner_radius`",
        type_default: "number, 0.01",
        meaning: "reflecting inner sphere, as a fraction of 𝔛_c, the outer shell's radius \
            when the centre collapses (𝔛_ta if that comes later): the same sphere for every \
            start and every N. App. C's 0.01 R₀ (R₀ the outer radius at the paper's start \
            t₀) is within 2% of it on the paper's central-ratio-3 run and within 24% on a \
            10¹⁵ M⊙/h peak; Δ_c moves by < 4·10⁻⁴ for 0.003–0.03 there; steps ∝ \
            1/`inner_radius`. In [10⁻⁴, 0.1]",
    },
    Key {
        section: "shells",
        keys: "`softening`",
        type_default: "number, 0",
        meaning: "thick-shell width w in the units of `inner_radius` (sec. soften), 0 ≤ w ≤ \
            `inner_radius`, global steps only; 0 = thin shells (the paper's results)",
    },
    Key {
        section: "shells",
        keys: "`crossing_steps`",
        type_default: "number, 16",
        meaning: "steps per overlap of a softened crossing, in (0, 1024]",
    },
    Key {
        section: "shells",
        keys: "`epsilon`",
        type_default: "number, 1e-10",
        meaning: "ε of the step criteria, in (0, 10⁻³]",
    },
    Key {
        section: "shells",
        keys: "`energy_tolerance`",
        type_default: "number, 1e-3",
        meaning: "energy drift above which a point is flagged (`energy_ok = no`, a warning), \
            in (0, 1]",
    },
    Key {
        section: "shells",
        keys: "`steps`",
        type_default: "`\"global\"` \\| `\"block\"`, `\"global\"`",
        meaning: "one adaptive step, or power-of-two block steps (taken where they skip most \
            kicks, the global step elsewhere): they pay once a core has collapsed far inside \
            the outer shells and most shells can take much longer steps than the fastest; on \
            the paper's run from t₀ they take ~65 % less CPU time (1.75 s against 4.9 s), on \
            fig_results_realistic's 10¹⁵ M_⊙/h peak at z_c = 0 ~83 % less (11 s against 67 s \
            for 4.4·10⁶ global steps); from an early start (a = 10⁻³) they pay too, once \
            the core has formed (central ratio 3, 10³ shells, c = 10⁻³: 0.053 s against 0.10 s)",
    },
    Key {
        section: "shells",
        keys: "`start`",
        type_default: "`\"auto\"` \\| `\"t0\"` \\| `\"early\"`, `\"auto\"`",
        meaning: "when the run starts (App. C). t0: the paper's t₀, when the innermost shell \
            reaches the inner sphere (eq:t0_in = eq:t0_out); a point without one (no crossing \
            before turn-around, or at large N an innermost shell that turns around inside the \
            sphere) is an error. early: at a = 10⁻³, whatever the profile (the expansion from \
            there adds steps: at 400 shells, c = 10⁻² and central ratio 3, 4 405 against 3 675 \
            from t₀). auto: t₀ where it exists, \
            else early; the run prints a note counting the points that fell back, the \
            `shell_start` column says which start each took, and the cost estimate prices the \
            start each will take",
    },
    Key {
        section: "shells",
        keys: "`convergence`",
        type_default: "`\"estimate\"` \\| `\"refine\"` \\| `\"off\"`, `\"estimate\"`",
        meaning: "never swept. `estimate`: every shell point gets two *companion points*, the \
            same point at ⌊N/2⌋ shells, once at its own and once at twice every safety \
            factor, and a Richardson estimate of its error (columns `delta_c_error` … below; \
            first order in 1/N from the point and the first companion, second in the safety \
            factor from the two companions, the orders measured without crossings; the step \
            error is measured at ⌊N/2⌋ shells, where the run costs half, and applies at N to \
            leading order). `refine`: the point doubles the resolution that dominates Δ_c's \
            error (N → 2N or every safety factor halved) until the error is within \
            `tolerance` or the next step would pass `max_shells`/`min_safety` or the cost \
            cap (a point's refinement spends at most `--max-cost` beyond its first round), \
            and reports the last run (`refine_stop` says why it stopped); the refinement \
            runs inside the point (its runs are not stored points of their own), needs \
            `collapse.stage = \"virial\"`. `off`: no companions, no estimate",
    },
    Key {
        section: "shells",
        keys: "`tolerance`",
        type_default: "number, 1e-3",
        meaning: "never swept; relative error of Δ_c (`delta_c_error`/`delta_c_extrapolated`) \
            below which a shell point is `converged`; `refine`'s goal. In (0, 1)",
    },
    Key {
        section: "shells",
        keys: "`max_shells`",
        type_default: "integer, 100000",
        meaning: "never swept; the most shells `refine` may use, 4 ≤ `max_shells` ≤ 2³¹ − 1 \
            and, with `refine`, ≥ `count`; `--shells-count` caps it too",
    },
    Key {
        section: "shells",
        keys: "`min_safety`",
        type_default: "number, 1e-5",
        meaning: "never swept; the smallest safety factor `refine` may use, > 0 and, with \
            `refine`, ≤ `safety_dyn`; `--shells-safety` raises it too",
    },
    Key {
        section: "sweep",
        keys: "`zip`",
        type_default: "list of lists of dotted keys",
        meaning: "lists that advance together instead of multiplying, e.g. \
            `[[\"initial.mass_msun_h\", \"initial.smoothing_mass_msun_h\"]]`",
    },
    Key {
        section: "output",
        keys: "`dir`",
        type_default: "path, `out/<file stem>`",
        meaning: "output directory (relative to the working directory; `--out` overrides)",
    },
    Key {
        section: "output",
        keys: "`plots`",
        type_default: "bool, true up to 10⁵ points, false above",
        meaning: "draw the figure (a figure holds its points in memory)",
    },
    Key {
        section: "output",
        keys: "`json`",
        type_default: "bool, true up to 10⁵ points, false above",
        meaning: "write `results.json` (about 2.9 kB a point)",
    },
    Key {
        section: "output",
        keys: "`figure`",
        type_default: "`\"delta-c\"` (default) \\| `\"columns\"` \\| `\"bands\"` \\| \
            `\"initial-profiles\"` \\| `\"mapping\"` \\| `\"turnaround-state\"` \\| \
            `\"mass-function\"` \\| `\"shell-example\"` \\| `\"table\"`",
        meaning: "what to draw",
    },
    Key {
        section: "output",
        keys: "`x`",
        type_default: "column",
        meaning: "abscissa of `delta-c` (default: the swept column with most values)",
    },
    Key {
        section: "output",
        keys: "`top_hat`, `top_hat_style`",
        type_default: "bool, true; a line pattern (as in `dashes`), `\"dashed\"`",
        meaning: "`delta-c`: draw the standard top-hat values at the same z_c, a black line \
            in both panels, in this pattern",
    },
    Key {
        section: "output",
        keys: "`panels`",
        type_default: "list of `[x, y, …]` (`bands`: `[x, mean, sigma]`)",
        meaning: "panels of `columns`/`bands` figures",
    },
    Key {
        section: "output",
        keys: "`top_x`",
        type_default: "column",
        meaning: "`columns`: a panel whose x is this column is drawn into the panel before \
            it, against a second x axis on top (fig_ke_u_v_beta: β below, c above)",
    },
    Key {
        section: "output",
        keys: "`color_by`, `panel_by`",
        type_default: "column, list of columns",
        meaning: "which swept column sets colours (others: dash patterns); one panel per \
            combination of these",
    },
    Key {
        section: "output",
        keys: "`dashes`",
        type_default: "list of `\"solid\"` \\| `\"dashed\"` \\| `\"dotted\"` \\| \
            `\"dot-dashed\"` \\| `\"dot-dot-dot-dashed\"`",
        meaning: "line patterns, in order, of the values of the column that sets the dash \
            pattern (the first varying one; the only one, when alone); for `columns` with a \
            panel of several y columns, of the y columns in the order the panels list them",
    },
    Key {
        section: "output",
        keys: "`log_x`, `log_y`",
        type_default: "bool",
        meaning: "log₁₀ axes",
    },
    Key {
        section: "output",
        keys: "`log_delta_c`",
        type_default: "bool, false",
        meaning: "`delta-c`: a log₁₀ Δ_c axis (the R_vir/R_ta panel stays linear)",
    },
    Key {
        section: "output",
        keys: "`record_shells`",
        type_default: "list of shell indices",
        meaning: "shells drawn by `shell-example`",
    },
    Key {
        section: "output",
        keys: "`columns`",
        type_default: "list of columns",
        meaning: "the CSV written by `figure = \"table\"` (`DIR/<name>.csv`)",
    },
    Key {
        section: "output",
        keys: "`title`, `caption`",
        type_default: "text",
        meaning: "figure title (label markup, below); caption used by `reproduce`'s \
            index.html",
    },
];

/// Every row of the ranges table, in order.
pub static RANGES: &[Range] = &[
    Range {
        keys: "`cosmology.omega_m`",
        allowed: "0 < Ω_m ≤ 10",
        why: "observed ≈ 0.3; beyond 10 no universe considered, and Ω_k, the background's \
            cubic head for overflow (Ω_m = 10³⁰⁸ was once \"a bouncing universe\")",
    },
    Range {
        keys: "`cosmology.omega_lambda`",
        allowed: "0 ≤ Ω_Λ ≤ 10",
        why: "a negative Λ is not supported; a bouncing universe (no big bang) inside the \
            range is its own error",
    },
    Range {
        keys: "`cosmology.h`",
        allowed: "0.1 ≤ h ≤ 2",
        why: "H₀ from 10 to 200 km/s/Mpc covers every value proposed",
    },
    Range {
        keys: "`cosmology.omega_b`",
        allowed: "0 ≤ Ω_b < Ω_m",
        why: "baryons are part of the matter; Ω_b = 0 is a pure-CDM spectrum",
    },
    Range {
        keys: "`cosmology.sigma8`",
        allowed: "0 < σ8 ≤ 5",
        why: "observed ≈ 0.8; beyond, every halo is a ν ≪ 1 fluctuation",
    },
    Range {
        keys: "`cosmology.n_s`",
        allowed: "0 ≤ n_s ≤ 2",
        why: "observed 0.965; every primordial tilt considered",
    },
    Range {
        keys: "`collapse.z_c`",
        allowed: "z_c ≥ 0",
        why: "collapse today or earlier",
    },
    Range {
        keys: "`initial.beta`",
        allowed: "β > 0",
        why: "β → 0 is the top-hat. At the no-crossing limit (`central_ratio = \"max\"`) β ≥ \
            7.5 is refused: 𝒰_ta and 𝒦_ta diverge there as ∫x^{4−2β/3}dx, so the `u_ta`, \
            `k_ta` columns would be infinite, although their difference and Δ_c stay finite \
            and continuous; `central_ratio` = limit·(1 − 10⁻⁹) gives the limit's Δ_c to \
            ~10⁻⁹ (`crates/collapse/tests/limit_grid.rs`)",
    },
    Range {
        keys: "`initial.central_ratio`",
        allowed: "≥ 1; ≤ 100 where the shell code may run (method `shells`/`auto`, stage \
            `turnaround` or later)",
        why: "the core collapses at ≈ ratio^{−3/2} of the outer turn-around time: above 100 \
            it has bounced on the inner sphere for thousands of its dynamical times, the \
            steps grow as (ratio − 1)^{1.5} (20 min for 10⁴ shells at the paper's safety at \
            100, 10 h at 1000) and the inner sphere sets the result (8 % energy drift at \
            200). A peak or table whose central ratio exceeds 100 is refused naming its \
            smoothing key or file",
    },
    Range {
        keys: "`initial.smoothing_mass_ratio`, `smoothing_mass_msun_h`",
        allowed: "10⁻¹⁰ ≤ M_f/M < 1",
        why: "the paper's peaks use 10⁻⁴–10⁻⁶; at 10⁻¹⁰ the central ratio is 17–177 (10⁹–10¹⁵ \
            M⊙/h) and the ν solve's cost grows ×2.5 per decade below (25 s at 10⁻¹², 70 s at \
            10⁻¹³ for 10¹⁵ M⊙/h)",
    },
    Range {
        keys: "`initial.mass_msun_h`, `initial.k_max_h_mpc`",
        allowed: "> 0, and inside the spectrum's valid range",
        why: "a spectrum whose k range is too narrow for any scale says so",
    },
    Range {
        keys: "`final.concentration`",
        allowed: "0 < c ≤ 100",
        why: "simulated halos have c ≈ 3–30; at c = 100 the scale radius is 1 % of R_vir, and \
            NFW and Hernquist there already have no virial radius for the paper's profiles \
            (an error saying so)",
    },
    Range {
        keys: "`final.alpha`",
        allowed: "0.05 ≤ α ≤ 1",
        why: "simulated halos: 0.12–0.3; α = 1 is an exponential sphere, larger α no halo; \
            below 0.05 the incomplete Γ loses accuracy",
    },
    Range {
        keys: "`final.file`, `initial.file`",
        allowed: "tables as described above",
        why: "a final density that rises outward is refused, naming the file and line; a \
            leading byte-order mark is skipped, other invisible characters are shown escaped",
    },
    Range {
        keys: "`shells.count`",
        allowed: "2 ≤ N ≤ 2³¹ − 1",
        why: "",
    },
    Range {
        keys: "`shells.safety`, `safety_dyn`, `safety_v`, `safety_a`",
        allowed: "10⁻⁷ ≤ c ≤ 0.1",
        why: "steps ∝ 1/c: 10⁻⁷ is 10³ times the paper's steps; above 0.1 a step exceeds a \
            tenth of the dynamical time",
    },
    Range {
        keys: "`shells.inner_radius`",
        allowed: "10⁻⁴ ≤ f ≤ 0.1",
        why: "Δ_c stable to 4·10⁻⁴ over 0.003–0.03; steps ∝ 1/f (10⁻³⁰⁰ never ended); a \
            sphere beyond 𝔛_c/10 reflects uncollapsed shells",
    },
    Range {
        keys: "`shells.softening`",
        allowed: "0 ≤ w ≤ `inner_radius`, global steps only",
        why: "",
    },
    Range {
        keys: "`shells.crossing_steps`",
        allowed: "0 < n_cross ≤ 1024",
        why: "a softened run's steps grow as n_cross (10³⁰⁰ never ended); 1024 resolves any \
            overlap",
    },
    Range {
        keys: "`shells.epsilon`",
        allowed: "0 < ε ≤ 10⁻³",
        why: "the floor must stay far below the shells' |ṽ|, |ã| (ε = 10³⁰⁰ shrank every step \
            to nothing)",
    },
    Range {
        keys: "`shells.energy_tolerance`",
        allowed: "0 < tolerance ≤ 1",
        why: "a relative drift",
    },
];

/// The backticked spans of a markdown cell, in order.
fn backticked(cell: &'static str) -> Vec<&'static str> {
    cell.split('`').skip(1).step_by(2).collect()
}

/// A markdown table row of these cells (an empty cell is `| |`).
fn row(cells: &[&str]) -> String {
    let mut line = String::from("|");
    for cell in cells {
        if cell.is_empty() {
            line.push_str(" |");
        } else {
            line.push(' ');
            line.push_str(cell);
            line.push_str(" |");
        }
    }
    line.push('\n');
    line
}

/// The key table of `docs/cli.md` ("Run files"): the header, the separator, then each
/// section's row (`| **[final]** (stage virial) | | |`) and its keys' rows; every line ends
/// in a newline.
pub fn markdown() -> String {
    let mut md = row(&["key", "type, default", "meaning, allowed"]);
    md.push_str("|---|---|---|\n");
    for section in SECTIONS {
        let mut title = format!("**[{}]**", section.name);
        if !section.note.is_empty() {
            title.push(' ');
            title.push_str(section.note);
        }
        md.push_str(&row(&[&title, "", ""]));
        for key in KEYS.iter().filter(|k| k.section == section.name) {
            md.push_str(&row(&[key.keys, key.type_default, key.meaning]));
        }
    }
    md
}

/// The ranges table of `docs/cli.md` ("Ranges"): the header, the separator and a row per
/// [`RANGES`] entry; every line ends in a newline.
pub fn ranges_markdown() -> String {
    let mut md = row(&["key", "allowed", "why"]);
    md.push_str("|---|---|---|\n");
    for range in RANGES {
        md.push_str(&row(&[range.keys, range.allowed, range.why]));
    }
    md
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::schema::{
        CollapseSection, CosmologySection, FinalSection, InitialSection, OutputSection, RunFile,
        ShellsSection, SweepSection,
    };
    use serde::de::{self, Deserialize, Deserializer, Visitor};
    use std::collections::BTreeSet;

    /// A deserializer that only records the field names a struct's `Deserialize` asks for:
    /// serde derive passes every name it accepts (after renames) to `deserialize_struct`.
    struct FieldNames<'a>(&'a mut Option<&'static [&'static str]>);

    impl<'de> Deserializer<'de> for FieldNames<'_> {
        type Error = de::value::Error;

        fn deserialize_any<V: Visitor<'de>>(self, _: V) -> Result<V::Value, Self::Error> {
            Err(de::Error::custom("not a struct"))
        }

        fn deserialize_struct<V: Visitor<'de>>(
            self,
            _name: &'static str,
            fields: &'static [&'static str],
            _visitor: V,
        ) -> Result<V::Value, Self::Error> {
            *self.0 = Some(fields);
            Err(de::Error::custom("fields recorded"))
        }

        serde::forward_to_deserialize_any! {
            bool i8 i16 i32 i64 i128 u8 u16 u32 u64 u128 f32 f64 char str string bytes
            byte_buf option unit unit_struct newtype_struct seq tuple tuple_struct map enum
            identifier ignored_any
        }
    }

    /// The fields serde accepts for `T`, a struct.
    fn fields<T: for<'de> Deserialize<'de>>() -> &'static [&'static str] {
        let mut names = None;
        let _ = T::deserialize(FieldNames(&mut names));
        names.expect("a struct's Deserialize calls deserialize_struct")
    }

    /// Each documented section's fields, from serde.
    fn schema() -> Vec<(&'static str, &'static [&'static str])> {
        vec![
            ("cosmology", fields::<CosmologySection>()),
            ("collapse", fields::<CollapseSection>()),
            ("initial", fields::<InitialSection>()),
            ("final", fields::<FinalSection>()),
            ("shells", fields::<ShellsSection>()),
            ("sweep", fields::<SweepSection>()),
            ("output", fields::<OutputSection>()),
        ]
    }

    /// Tables of a run file the key table leaves out, and why.
    const UNDOCUMENTED_TABLES: &[(&str, &str)] = &[
        // written by deltac into resolved.toml (docs/cli.md, "Outputs"), not by users
        ("deltac", "provenance"),
        // the point tables of resolved.toml before deltac 0.1, read and ignored
        ("points", "legacy"),
    ];

    const BLESS: &str = "DELTAC_BLESS=1 cargo test -p deltac-runs keys";

    /// The generated parts of docs/cli.md: begin marker, end marker, contents.
    fn generated() -> [(String, &'static str, String); 2] {
        let begin = |what: &str| {
            format!(
                "<!-- run-file {what}: generated from crates/runs/src/keys.rs; regenerate with \
                 {BLESS} -->\n"
            )
        };
        [
            (begin("keys"), "<!-- end of run-file keys -->\n", markdown()),
            (
                begin("ranges"),
                "<!-- end of run-file ranges -->\n",
                ranges_markdown(),
            ),
        ]
    }

    /// `text` with the part between each pair of markers (a blank line, the table, a blank
    /// line) replaced by what this module renders.
    fn regenerate(text: &str) -> String {
        let mut text = text.to_string();
        for (begin, end, table) in generated() {
            let count = |m: &str| text.lines().filter(|l| format!("{l}\n") == m).count();
            assert!(
                count(&begin) == 1 && count(end) == 1,
                "docs/cli.md needs the line {begin:?} once and, after it, {end:?} once"
            );
            let start = text.find(&begin).expect("counted") + begin.len();
            let stop = start + text[start..].find(end).expect("the end marker follows");
            text.replace_range(start..stop, &format!("\n{table}\n"));
        }
        text
    }

    #[test]
    fn docs_cli_md_is_generated_from_this_module() {
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../docs/cli.md");
        let text = std::fs::read_to_string(path).expect("docs/cli.md");
        let want = regenerate(&text);
        if std::env::var("DELTAC_BLESS").as_deref() == Ok("1") {
            if want != text {
                std::fs::write(path, &want).expect("docs/cli.md written");
            }
            return;
        }
        if let Some((n, (have, want))) = text
            .lines()
            .zip(want.lines())
            .enumerate()
            .find(|(_, (a, b))| a != b)
        {
            panic!(
                "docs/cli.md's generated run-file tables differ from crates/runs/src/keys.rs \
                 at line {}:\n  docs:    {have}\n  keys.rs: {want}\nedit keys.rs (not the \
                 tables in docs/cli.md) and regenerate with `{BLESS}`",
                n + 1
            );
        }
        assert!(
            text == want,
            "docs/cli.md's generated run-file tables differ from crates/runs/src/keys.rs in \
             length: regenerate with `{BLESS}`"
        );
    }

    #[test]
    fn keys_documented_are_the_fields_serde_accepts() {
        // the sections: a run file's tables, less the undocumented ones
        let tables: BTreeSet<&str> = fields::<RunFile>().iter().copied().collect();
        let mut documented: BTreeSet<&str> = SECTIONS.iter().map(|s| s.name).collect();
        assert_eq!(documented.len(), SECTIONS.len(), "a section listed twice");
        documented.extend(UNDOCUMENTED_TABLES.iter().map(|(t, _)| *t));
        assert_eq!(tables, documented, "the run file's tables against SECTIONS");
        let schema = schema();
        let sections: Vec<&str> = schema.iter().map(|(s, _)| *s).collect();
        let listed: Vec<&str> = SECTIONS.iter().map(|s| s.name).collect();
        assert_eq!(sections, listed, "schema() lists every documented section");

        for key in KEYS {
            assert!(
                listed.contains(&key.section),
                "{key:?}: no such section in SECTIONS"
            );
            assert!(!key.names().is_empty(), "{key:?}: no backticked key");
        }
        for (section, accepted) in schema {
            let accepted: BTreeSet<&str> = accepted.iter().copied().collect();
            let mut documented = BTreeSet::new();
            for key in KEYS.iter().filter(|k| k.section == section) {
                for name in key.names() {
                    assert!(
                        documented.insert(name),
                        "[{section}] `{name}` is documented twice"
                    );
                }
            }
            let missing: Vec<_> = accepted.difference(&documented).collect();
            let unknown: Vec<_> = documented.difference(&accepted).collect();
            assert!(
                missing.is_empty() && unknown.is_empty(),
                "[{section}]: keys the run file accepts but keys.rs does not document: \
                 {missing:?}; keys keys.rs documents but the run file refuses: {unknown:?}"
            );
        }
    }

    #[test]
    fn keys_serde_lists_are_what_the_parser_refuses_against() {
        // the parser itself: an unknown key in each section is refused with the same list
        for (section, accepted) in schema() {
            let text = format!("[{section}]\nnot_a_key = 1\n");
            let err = toml::from_str::<RunFile>(&text)
                .expect_err("an unknown key")
                .to_string();
            assert!(err.contains("unknown field `not_a_key`"), "{err}");
            for name in accepted {
                assert!(
                    err.contains(&format!("`{name}`")),
                    "[{section}] {name}: {err}"
                );
            }
        }
    }

    #[test]
    fn keys_of_the_ranges_table_exist() {
        let schema = schema();
        for range in RANGES {
            let names = range.names();
            assert!(!names.is_empty(), "{range:?}: no backticked key");
            for name in names {
                let (section, key) = name.split_once('.').expect("dotted");
                let known = schema
                    .iter()
                    .find(|(s, _)| *s == section)
                    .is_some_and(|(_, fields)| fields.contains(&key));
                assert!(known, "ranges table: `{name}` is no key of a run file");
            }
        }
    }

    #[test]
    fn keys_names_split_rows() {
        let names = |keys| {
            Key {
                section: "shells",
                keys,
                type_default: "",
                meaning: "",
            }
            .names()
        };
        assert_eq!(names("`count`"), ["count"]);
        assert_eq!(names("`a` / `b`"), ["a", "b"]);
        assert_eq!(names("`a`, `b`, `c`"), ["a", "b", "c"]);
        let range = Range {
            keys: "`final.file`, `initial.file`, `beta`",
            allowed: "",
            why: "",
        };
        assert_eq!(
            range.names(),
            ["final.file", "initial.file", "initial.beta"]
        );
        assert_eq!(row(&["a", "", "b"]), "| a | | b |\n");
    }
}
