"""A real client: hmf and Colossus, installed from the package registry into the test
environment, take deltac's Δ_c as their spherical-overdensity definition; hmf's Watson
mass-function ratio f_Δ/f_178m must equal deltac.watson_rescaling.

Skipped, with the reason, when the registry cannot be reached or the install fails."""

import warnings

import numpy as np
import pytest

import deltac
from conftest import require

#: At z = 0, Ω_m(z) = Ω_m in both codes (astropy's radiation enters only at z > 0), so the
#: Watson formula and the Δ_c → Δ_m conversion are the same arithmetic: observed 4e-16.
SAME_ARITHMETIC_TOL = 1e-12
#: Colossus's mass-definition strings ("…c") take integers, so Δ_c is handed over rounded;
#: its ρ_Δ and our Δ·ρ_c then differ by the order of the operations only.
STRING_ROUND_TRIP_TOL = 1e-12


@pytest.fixture(scope="module")
def clients():
    """hmf and colossus, installed with pip into this interpreter if missing."""
    hmf, colossus = require("hmf", "colossus")
    warnings.simplefilter("ignore")
    return hmf, colossus


def _colossus_wmap7():
    from colossus.cosmology import cosmology
    return cosmology.setCosmology("deltac-wmap7", {
        "flat": True, "H0": 70.0, "Om0": 0.27, "Ob0": 0.046, "sigma8": 0.81, "ns": 0.97,
        "relspecies": False})


def test_colossus_cosmology_and_so_definitions(clients):
    from colossus.halo import mass_so
    col = _colossus_wmap7()
    cosmo = deltac.Cosmology.from_colossus(col)
    assert (cosmo.omega_m, cosmo.omega_lambda, cosmo.h, cosmo.omega_b, cosmo.sigma8,
            cosmo.n_s) == (0.27, 0.73, 0.7, 0.046, 0.81, 0.97)
    for z in (0.0, 1.0, 3.0):
        # Colossus's "vir" is Bryan & Norman's fit, as deltac.bryan_norman.
        vir = mass_so.densityThreshold(z, "vir") / col.rho_c(z)
        assert abs(vir / deltac.bryan_norman(cosmo, z) - 1) < SAME_ARITHMETIC_TOL
        # deltac's Δ_c of a realistic halo as a Colossus mass definition.
        dc = round(deltac.delta_c(cosmo, z, deltac.PowerLaw(1.0, 1.479), deltac.NFW(5.0)))
        threshold = mass_so.densityThreshold(z, f"{dc}c") / col.rho_c(z)
        assert abs(threshold / dc - 1) < STRING_ROUND_TRIP_TOL
        m = 1e12
        r_kpc = mass_so.M_to_R(m, z, f"{dc}c")
        rho = m / (4.0 / 3.0 * np.pi * r_kpc ** 3)  # M_⊙/h per (kpc/h)³, physical
        assert abs(rho / (dc * col.rho_c(z)) - 1) < STRING_ROUND_TRIP_TOL


def test_hmf_watson_ratio_equals_watson_rescaling(clients):
    from hmf import MassFunction
    from hmf.halos import mass_definitions as md
    cosmo = deltac.Cosmology(omega_m=0.27, omega_lambda=0.73, h=0.7, omega_b=0.046,
                             sigma8=0.81, n_s=0.97)
    z = 0.0
    common = dict(z=z, hmf_model="Watson", transfer_model="EH", sigma_8=0.81, n=0.97,
                  cosmo_params={"Om0": 0.27, "H0": 70.0, "Ob0": 0.046}, Mmin=10, Mmax=15)
    for initial, final in ((deltac.PowerLaw(1.0, 1.479), deltac.NFW(5.0)),
                           (deltac.TopHat(), deltac.TopHatHalo())):
        dc = deltac.delta_c(cosmo, z, initial, final)
        so = MassFunction(mdef_model=md.SOCritical, mdef_params={"overdensity": dc}, **common)
        ref = MassFunction(mdef_model=md.SOMean, mdef_params={"overdensity": 178}, **common)
        assert np.all(so.sigma == ref.sigma) and np.all(np.isfinite(so.sigma))
        ratio = so.fsigma / ref.fsigma
        gamma = deltac.watson_rescaling(cosmo, dc, so.sigma, z)
        assert np.max(np.abs(ratio / gamma - 1)) < SAME_ARITHMETIC_TOL
        # The same Δ given over the mean density.
        mean = deltac.delta_c(cosmo, z, initial, final, reference="mean")
        gamma_m = deltac.watson_rescaling(cosmo, mean, so.sigma, z, reference="mean")
        assert np.max(np.abs(gamma_m / gamma - 1)) < SAME_ARITHMETIC_TOL


#: Colossus's NFW profile evaluates M(<r) and r_s in closed form from (M_200c, c_200c); the
#: two codes' ρ_c(z) and the radius arithmetic agree to rounding (deltac's conversion is a
#: root solve to the last bits, crates/virial/tests).
COLOSSUS_CONVERSION_TOL = 1e-9


def test_realistic_halo_example_feeds_hmf_and_colossus(clients, repo):
    """examples/realistic_halo_hmf_colossus.py: Colossus's own NFW profile of deltac's
    (M_200c, c_200c) holds the halo's mass M inside its own radius (mean density Δ_c ρ_c) at
    the halo's concentration, and hmf takes its Δ_c as an SO definition."""
    import runpy
    example = runpy.run_path(str(repo / "examples" / "realistic_halo_hmf_colossus.py"))
    got = example["main"]()
    assert got["inside_turnaround"]
    assert abs(got["mass_colossus"] / 1e14 - 1) < COLOSSUS_CONVERSION_TOL
    assert abs(got["concentration_colossus"] / got["concentration"] - 1) < COLOSSUS_CONVERSION_TOL
    assert 0.0 < got["delta_c"] < 200.0 and got["concentration"] > got["c200c"]
    # hmf's Watson ratio at its σ(M) is deltac's Watson rescaling of the same Δ_c
    gamma = deltac.watson_rescaling(deltac.Cosmology.planck18(), got["delta_c"],
                                    got["sigma_hmf"], 0.0)
    assert abs(got["watson_ratio_hmf"] / gamma - 1) < SAME_ARITHMETIC_TOL


def test_from_astropy_takes_astropy_s_background(clients):
    """astropy (an hmf dependency) carries Ω_m, Ω_k, H0 and Ω_b; σ8 and n_s are given. A
    flat astropy cosmology stays flat (deltac has no radiation: Ω_Λ = 1 − Ω_m − Ω_k)."""
    from astropy.cosmology import FlatLambdaCDM, Planck18
    flat = FlatLambdaCDM(H0=70.0, Om0=0.27, Ob0=0.046, Tcmb0=0.0)
    cosmo = deltac.Cosmology.from_astropy(flat, sigma8=0.81, n_s=0.97)
    assert cosmo == deltac.Cosmology.wmap7()
    p18 = deltac.Cosmology.from_astropy(Planck18)
    # Ω_m counts the neutrinos, as Planck's; Ω_Λ takes the photons (5e-5): the preset's
    # (0.3111, 0.6889) to the 1e-4 of astropy's own rounding of Planck's table.
    assert p18.omega_m == Planck18.Om0 + Planck18.Onu0 and p18.omega_k == 0.0
    preset = deltac.Cosmology.planck18()
    assert abs(p18.omega_m - preset.omega_m) < 1e-4
    assert abs(p18.omega_lambda - preset.omega_lambda) < 1e-4
    assert deltac.bryan_norman(p18, 0.0) > 0  # flat: the fit applies
    assert p18.h == Planck18.H0.value / 100 and (p18.sigma8, p18.n_s) == (0.8102, 0.9665)
    with pytest.raises(TypeError):
        deltac.Cosmology.from_astropy(flat, sigma8="high")


def test_dask_example_maps_shell_runs_over_a_local_cluster(repo):
    """examples/dask_shell_grid.py: the grid's Collapse results come back from dask's worker
    processes equal, bit for bit, to the same runs made here."""
    require("dask", "distributed", packages=["dask[distributed]"])
    import runpy
    example = runpy.run_path(str(repo / "examples" / "dask_shell_grid.py"))
    table = example["main"](workers=2)
    assert sorted(table) == sorted(example["GRID"])
    for (beta, ratio), result in table.items():
        assert result == example["one_run"](beta, ratio)
        assert result.method == "shells" and result.steps > 0
        # 400 shells: the shells' Δ_c is the identity's to the run's resolution (0.3–0.7/N
        # from the mass bins, the shell code against the energy identity, docs/library.md), well inside 5 %.
        assert abs(result.delta_c / result.delta_c_identity - 1) < 0.05
