"""Known values through the Python API, each against a path independent of deltac's code."""

import math
import warnings

import numpy as np
import pytest

import deltac

#: 18π² is closed form (eq:delta_c); deltac's analytic path agrees to a few ulps.
CLOSED_FORM_TOL = 1e-12
#: The independent paths below integrate with scipy's quad at 1e-12 relative and solve roots
#: to 1e-14 (observed agreement: 1e-15); 1e-10 leaves room for quad's error estimate.
INDEPENDENT_TOL = 1e-10
#: The paper quotes (δ̄_i(0)/δ̄_i(R_i))_max = 1.479450 for (0.27, 0.73) at z_c = 0 (sec.
#: mapping_gen); 5e-5 is its last quoted digit with rounding.
PAPER_LIMIT_TOL = 5e-5
#: tab:mf_stuff reproduced within 0.2% with the CAMB spectrum cut at 1000 h/Mpc
#: (data/README.md, tests/peaks_reference.rs).
MF_TABLE_TOL = 2e-3

EDS = deltac.Cosmology.eds()
WMAP7 = deltac.Cosmology.wmap7()


def rel(a, b):
    return abs(a / b - 1.0)


def test_eds_top_hat_is_18_pi_squared():
    """eq:delta_c: (3π/2)² (R_ta/R_vir)³ = 18π² for R_vir/R_ta = 1/2, at every z_c."""
    want = 18.0 * math.pi ** 2
    got = deltac.delta_c(EDS, 0.0, deltac.TopHat(), deltac.TopHatHalo())
    assert rel(got, want) < CLOSED_FORM_TOL
    for v in deltac.top_hat_delta_c(EDS, [0.0, 1.0, 5.0]):
        assert rel(v, want) < CLOSED_FORM_TOL
    # Relative to the mean density it is the same in E-dS (Ω_m(z) = 1).
    mean = deltac.delta_c(EDS, 2.0, deltac.TopHat(), deltac.TopHatHalo(), reference="mean")
    assert rel(mean, want) < CLOSED_FORM_TOL


def test_eds_growth_is_the_scale_factor():
    z = np.array([0.0, 0.5, 3.0])
    assert np.all(np.abs(deltac.growth(EDS, z) * (1 + z) - 1) < CLOSED_FORM_TOL)


def test_eds_no_crossing_limit_is_two_to_the_two_thirds():
    """eq:t_ta_max in E-dS: (δ̄_i(0)/δ̄_i(R_i))_max = 2^{2/3} (issue 3)."""
    assert rel(deltac.no_crossing_limit(EDS, 0.0), 2 ** (2 / 3)) < CLOSED_FORM_TOL


def test_lcdm_no_crossing_limit_is_the_papers():
    assert abs(deltac.no_crossing_limit(WMAP7, 0.0) - 1.479450) < PAPER_LIMIT_TOL


def independent_top_hat(omega_m, omega_lambda, z_c):
    """Top-hat Δ_c over ρ_c(z_c) in flat ΛCDM, from scratch (units H0 = 1, GM = Ω_m/2).

    The shell obeys R'' = −Ω_m/(2R²) + Ω_Λ R; it turns around at R_ta when its energy is
    E = Ω_m/R_ta + Ω_Λ R_ta², after t_ta = ∫_0^{R_ta} dR/√(Ω_m/R + Ω_Λ R² − E), and collapses
    at 2 t_ta, which must equal the background age t(a_c) = (2/(3√Ω_Λ)) asinh(√(Ω_Λ/Ω_m) a_c^{3/2}).
    Energy conservation with the virial theorem including Λ (Lahav et al. 1991, MNRAS 251,
    128) gives y = R_vir/R_ta from 2q y³ − (2 + q) y + 1 = 0, q = 2Ω_Λ R_ta³/Ω_m, and
    Δ_c = Ω_m/(E(z_c)² (y R_ta)³).
    """
    integrate = pytest.importorskip("scipy.integrate")
    optimize = pytest.importorskip("scipy.optimize")

    def t_ta(r_ta):
        # R = R_ta (1 − u²): Ω_m/R + Ω_Λ R² − E = R_ta u² [Ω_m/(R R_ta) − Ω_Λ (R_ta + R)], so
        # dR/√(…) = 2√R_ta du/√(Ω_m/(R R_ta) − Ω_Λ (R_ta + R)), regular at turn-around.
        def integrand(u):
            r = r_ta * (1 - u * u)
            if r <= 0:
                return 0.0
            return 2 * math.sqrt(r_ta) / math.sqrt(omega_m / (r * r_ta) - omega_lambda * (r_ta + r))
        return integrate.quad(integrand, 0.0, 1.0, epsabs=0, epsrel=1e-11, limit=200)[0]

    a_c = 1 / (1 + z_c)
    age = 2 / (3 * math.sqrt(omega_lambda)) * math.asinh(
        math.sqrt(omega_lambda / omega_m) * a_c ** 1.5)
    # A shell turns around only below R³ = Ω_m/(2Ω_Λ), where Λ's push equals gravity.
    r_max = (omega_m / (2 * omega_lambda)) ** (1 / 3) * (1 - 1e-9)
    # The bracket's upper end probes R_ta → R_max, where t_ta diverges and quad warns of
    # roundoff; the root itself lies well inside.
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", integrate.IntegrationWarning)
        r_ta = optimize.brentq(lambda r: 2 * t_ta(r) - age, 1e-3 * a_c, min(a_c, r_max),
                               xtol=1e-15, rtol=1e-14)
    q = 2 * omega_lambda * r_ta ** 3 / omega_m
    y = optimize.brentq(lambda y: 2 * q * y ** 3 - (2 + q) * y + 1, 1e-3, 0.5, xtol=1e-16,
                        rtol=1e-15)
    e2 = omega_m / a_c ** 3 + omega_lambda
    return omega_m / (e2 * (y * r_ta) ** 3)


@pytest.mark.parametrize("z_c", [0.0, 0.5, 1.0, 3.0])
def test_lcdm_top_hat_against_an_independent_integration(z_c):
    want = independent_top_hat(0.27, 0.73, z_c)
    assert rel(deltac.top_hat_delta_c(WMAP7, z_c), want) < INDEPENDENT_TOL
    got = deltac.delta_c(WMAP7, z_c, deltac.TopHat(), deltac.TopHatHalo())
    assert rel(got, want) < INDEPENDENT_TOL


def test_lcdm_growth_against_the_heath_integral_by_quadrature():
    """D(a) = (5Ω_m/2) E(a) ∫_0^a da'/(a'E(a'))³ by scipy's quad (Heath 1977)."""
    integrate = pytest.importorskip("scipy.integrate")
    om, ol = 0.27, 0.73
    e = lambda a: math.sqrt(om / a ** 3 + ol)  # noqa: E731
    for z in (0.0, 1.0, 4.0):
        a = 1 / (1 + z)
        j = integrate.quad(lambda x: 1 / (x * e(x)) ** 3 if x > 0 else 0.0, 0, a,
                           epsabs=0, epsrel=1e-13)[0]
        assert rel(deltac.growth(WMAP7, z), 2.5 * om * e(a) * j) < INDEPENDENT_TOL


def test_watson_rescaling_closed_form_and_its_fixed_point():
    """Watson et al. (2013) eqs. 13–15 written out here; Γ(Δ = 178 mean) = 1."""
    z, sigma = 0.5, np.array([0.5, 1.0, 2.0])
    omz = 0.27 * (1 + z) ** 3 / (0.27 * (1 + z) ** 3 + 0.73)
    delta_crit = 100.0
    x = delta_crit / omz / 178.0
    want = np.exp(0.023 * (x - 1)) * x ** (-0.456 * omz - 0.139) * np.exp(
        0.072 * (1 - x) / sigma ** 2.130)
    got = deltac.watson_rescaling(WMAP7, delta_crit, sigma, z)
    assert np.all(np.abs(got / want - 1) < CLOSED_FORM_TOL)
    one = deltac.watson_rescaling(WMAP7, 178.0, sigma, z, reference="mean")
    assert np.all(np.abs(one - 1) < CLOSED_FORM_TOL)


def test_bryan_norman_is_its_fit():
    """18π² + 82x − 39x², x = Ω_m(z) − 1 (flat)."""
    for z in (0.0, 1.0):
        x = 0.27 * (1 + z) ** 3 / (0.27 * (1 + z) ** 3 + 0.73) - 1
        want = 18 * math.pi ** 2 + 82 * x - 39 * x * x
        assert rel(deltac.bryan_norman(WMAP7, z), want) < CLOSED_FORM_TOL


def test_paper_table_mf_stuff(repo):
    """tab:mf_stuff (data/tab_mf_stuff_paper.csv): σ_0, γ, r_* of the CAMB spectrum smoothed
    at M_f, through deltac.run at stage "spectrum"."""
    rows = [line.split(",") for line in (repo / "data" / "tab_mf_stuff_paper.csv")
            .read_text().splitlines() if line and not line.startswith("#")]
    table = [[float(v) for v in r] for r in rows]  # M_f, r_*, γ, σ_0
    assert len(table) >= 5 and all(len(r) == 4 for r in table)
    masses = [r[0] for r in table]
    points = deltac.run({
        "collapse": {"stage": "spectrum"},
        "initial": {"profile": "peak", "smoothing_mass_msun_h": masses,
                    "power_spectrum": str(repo / "data" / "pk_wmap7_camb.dat"),
                    "k_max_h_mpc": 1000.0},
    })
    for (mf, r_star, gamma, sigma0), p in zip(table, points):
        assert p["smoothing_mass_msun_h"] == mf
        assert rel(p["r_star"], r_star) < MF_TABLE_TOL, (mf, p["r_star"], r_star)
        assert rel(p["gamma"], gamma) < MF_TABLE_TOL, (mf, p["gamma"], gamma)
        assert rel(p["sigma0"], sigma0) < MF_TABLE_TOL, (mf, p["sigma0"], sigma0)


def test_paper_nu_table_grows_with_collapse_redshift(repo):
    """tab:nu_table's values are withheld from our copy of the paper (data/README.md); its
    grid through Python must give ν rising with z_c at fixed (M, M_f/M) (App. B: earlier
    collapse needs a higher peak); the values themselves are compared bit for bit with the
    CLI's in test_identity.py."""
    points = deltac.run(repo / "runs" / "tab_nu_table.toml")
    assert len(points) == 8 * 4 * 3
    for m in (1e15, 1e13, 1e11, 1e9):
        for q in (1e-4, 1e-5, 1e-6):
            nus = [p["nu"] for p in points
                   if p["mass_msun_h"] == m and p["smoothing_mass_ratio"] == q]
            assert len(nus) == 8 and all(b > a for a, b in zip(nus, nus[1:])), (m, q, nus)


def test_docstring_examples_run():
    """The examples shown by help() (18π² in E-dS for delta_c) are what the package returns."""
    import doctest
    result = doctest.testmod(deltac, extraglobs={"deltac": deltac})
    assert result.attempted >= 1 and result.failed == 0
