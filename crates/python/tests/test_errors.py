"""Every bad-input class of the CLI (crates/cli/src/resolve.rs, crates/cli/tests/errors.rs)
raises ValueError — TypeError for a wrong type — with the CLI's one-line message: the run-file
key, the value given and what is allowed."""

import pathlib
import subprocess

import numpy as np
import pytest

import deltac

W = deltac.Cosmology.wmap7()
TH, HALO = deltac.TopHat(), deltac.NFW(5.0)


def dc(**kw):
    """delta_c with one keyword changed from a valid call."""
    args = dict(cosmology=W, z_c=0.0, initial=TH, final=HALO)
    args.update(kw)
    return lambda: deltac.delta_c(args.pop("cosmology"), args.pop("z_c"), args.pop("initial"),
                                  args.pop("final"), **args)


def shells(**kw):
    return dc(initial=deltac.PowerLaw(1.0, 3.0), method="shells", shells=kw)


VALUE_ERRORS = [
    # [cosmology]
    (lambda: deltac.Cosmology(omega_m=0.0), "cosmology.omega_m = 0: allowed 0 < Ω_m ≤ 10"),
    (lambda: deltac.Cosmology(omega_lambda=float("inf")), "cosmology.omega_lambda = inf"),
    (lambda: deltac.Cosmology(h=-0.7), "cosmology.h = -0.7: allowed 0.1 ≤ h ≤ 2"),
    (lambda: deltac.Cosmology(omega_b=0.3), "cosmology.omega_b = 0.3: allowed 0 ≤ Ω_b < Ω_m"),
    (lambda: deltac.Cosmology(sigma8=0.0), "cosmology.sigma8 = 0: allowed 0 < σ8 ≤ 5"),
    (lambda: deltac.Cosmology(n_s=float("nan")), "cosmology.n_s = NaN: allowed 0 ≤ n_s ≤ 2"),
    (lambda: deltac.Cosmology(omega_m=1e308), "cosmology.omega_m = 1e308: allowed 0 < Ω_m ≤ 10"),
    (lambda: deltac.Cosmology(preset="wmap9"), "key `cosmology.preset` = \"wmap9\": unknown variant"),
    # [collapse]
    (dc(z_c=-1.0), "collapse.z_c = -1: allowed z_c ≥ 0"),
    (dc(z_c=np.array([0.0, float("nan")])), "collapse.z_c = NaN: allowed z_c ≥ 0"),
    (dc(method="numeric"), "key `collapse.method` = \"numeric\": unknown variant `numeric`"),
    (dc(seed="guess"), "key `collapse.seed` = \"guess\": unknown variant `guess`"),
    (dc(reference="virial"), 'reference = "virial": allowed "critical" or "mean"'),
    # [initial]
    (lambda: deltac.PowerLaw(-1.0), "initial.beta = -1: allowed β > 0"),
    (lambda: deltac.PowerLaw(1.0, 0.5), "initial.central_ratio = 0.5: allowed δ̄_i(0)/δ̄_i(R_i) ≥ 1"),
    (lambda: deltac.PowerLaw(1.0, "min"), "key `initial.central_ratio` = \"min\""),
    (lambda: deltac.Peak(-1e12, smoothing_ratio=1e-5), "initial.mass_msun_h = -1e12: allowed M > 0"),
    (lambda: deltac.Peak(1e12), "initial.smoothing_mass_msun_h = (missing): a peak needs"),
    (lambda: deltac.Peak(1e12, smoothing_mass=1e7, smoothing_ratio=1e-5), "give either smoothing_mass_msun_h or smoothing_mass_ratio, not both"),
    (lambda: deltac.Peak(1e12, smoothing_ratio=2.0), "initial.smoothing_mass_ratio = 2: allowed 0 < M_f/M < 1"),
    (lambda: deltac.Peak(1e12, smoothing_mass=-5.0), "initial.smoothing_mass_msun_h = -5: allowed M_f > 0"),
    (lambda: deltac.Peak(1e12, smoothing_ratio=1e-5, k_max=0.0), "initial.k_max_h_mpc = 0: allowed k_max > 0"),
    (lambda: deltac.Peak(1e12, smoothing_ratio=1e-5, growth="linear"), "initial.growth = \"linear\": one of"),
    (lambda: deltac.Peak(1e12, smoothing_ratio=1e-5, power_spectrum="no-such.dat"), "initial.power_spectrum = \"no-such.dat\": no such file"),
    (lambda: deltac.TableProfile([0.0, 0.5, 1.0], [2.0, 1.5, 1.0]), "TableProfile(x, shape): "),
    # [final]
    (lambda: deltac.NFW(0.0), "final.concentration = 0: allowed 0 < c ≤ 100"),
    (lambda: deltac.Hernquist(-2.0), "final.concentration = -2: allowed 0 < c ≤ 100"),
    (lambda: deltac.Einasto(0.0, 5.0), "final.alpha = 0: allowed 0.05 ≤ α ≤ 1"),
    (lambda: deltac.TableHalo([0.0, 1.0], [1.0, 1.0]), "TableHalo(w, density): "),
    # [shells]
    (shells(count=1), "shells.count = 1: allowed N_shells ≥ 2"),
    (shells(safety=0.0), "shells.safety = 0: allowed 1e-7 ≤ c ≤ 0.1"),
    (shells(safety_v=-1.0), "shells.safety_v = -1: allowed 1e-7 ≤ c ≤ 0.1"),
    (shells(inner_radius=1.5), "shells.inner_radius = 1.5: allowed 1e-4 ≤ r_in ≤ 0.1"),
    (shells(softening=0.5), "shells.softening = 0.5: allowed 0 ≤ w ≤ shells.inner_radius"),
    (shells(softening=1e-4, steps="block"), "shells.softening = 0.0001: softening needs shells.steps = \"global\""),
    (shells(crossing_steps=0.0), "shells.crossing_steps = 0: allowed 0 < n_cross ≤ 1024"),
    (shells(epsilon=0.0), "shells.epsilon = 0: allowed 0 < ε ≤ 1e-3"),
    (shells(energy_tolerance=0.0), "shells.energy_tolerance = 0: allowed 0 < tolerance ≤ 1"),
    (shells(epsilon=1e300), "shells.epsilon = 1e300: allowed 0 < ε ≤ 1e-3"),
    (lambda: deltac.NFW(1000.0), "final.concentration = 1000: allowed 0 < c ≤ 100"),
    (shells(counts=10), "key `shells.counts` = 10: unknown field `counts`"),
    # a collapse the analytic mapping refuses: shells cross before turn-around
    (dc(initial=deltac.PowerLaw(1.0, 3.0), method="analytic"),
     "analytic collapse (initial.central_ratio = 3, limit 1.479"),
    # helpers
    (lambda: deltac.growth(W, -1.0), "z = -1: allowed −1 < z < ∞"),
    # a huge value is echoed in its shortest form, as the CLI echoes it, not in 301 digits
    (lambda: deltac.growth(W, -1e300), "z = -1e300: allowed −1 < z < ∞"),
    (lambda: deltac.watson_rescaling(W, -5.0, 1.0, 0.0), "delta"),
    (lambda: deltac.watson_rescaling(W, 200.0, 0.0, 0.0), "sigma"),
    (lambda: deltac.top_hat_delta_c(W, -0.5), "collapse.z_c = -0.5: allowed z_c ≥ 0"),
    (lambda: deltac.bryan_norman(deltac.Cosmology(omega_lambda=0.5), 0.0), "bryan_norman: not defined"),
    # run(dict) with the run-file schema
    (lambda: deltac.run({"initial": {"profile": "power-law", "beta": 1, "slope": 2}}), "key `initial.slope` = 2: unknown field `slope`"),
    (lambda: deltac.run({"intial": {}}), "unknown field `intial`"),
    (lambda: deltac.run({"initial": {}}), "initial.profile = (missing): required"),
]


@pytest.mark.parametrize("call,message", VALUE_ERRORS, ids=[m[:40] for _, m in VALUE_ERRORS])
def test_bad_value_raises_value_error_naming_it(call, message):
    with pytest.raises(ValueError) as e:
        call()
    text = str(e.value)
    assert message in text, text
    assert "\n" not in text


TYPE_ERRORS = [
    (lambda: deltac.PowerLaw("two"), "beta"),
    (lambda: deltac.NFW(None), "concentration"),
    (lambda: deltac.Cosmology(h="0.7"), "h"),
    (lambda: deltac.Peak(1e12, smoothing_ratio=1e-5, growth=3), "growth"),
    (dc(z_c="zero"), "z_c"),
    (dc(cosmology="wmap7"), "cosmology"),
    (dc(initial=HALO), "initial"),
    (dc(final=TH), "final"),
    (dc(shells=[("count", 2)]), "shells"),
    (lambda: deltac.run(42), "config"),
    (lambda: deltac.run({"initial": {"profile": "power-law", "beta": "one"}}), "initial.beta"),
    (lambda: deltac.TableProfile([[0.0, 1.0]], [1.0]), "x"),
]


@pytest.mark.parametrize("call,name", TYPE_ERRORS, ids=[n for _, n in TYPE_ERRORS])
def test_wrong_type_raises_type_error_naming_it(call, name):
    with pytest.raises(TypeError) as e:
        call()
    assert name in str(e.value), str(e.value)


def test_bad_run_file_gives_exactly_the_cli_message(cli, tmp_path):
    """deltac.run(path) raises with the text `deltac run` prints after `deltac: error: `."""
    f = tmp_path / "bad.toml"
    f.write_text('[collapse]\nz_c = 0\n\n[initial]\nprofile = "power-law"\nbeta = -2\n')
    done = subprocess.run([cli, "run", str(f), "--out", str(tmp_path / "o"), "--quiet"],
                          capture_output=True, text=True, stdin=subprocess.DEVNULL)
    assert done.returncode == 1
    with pytest.raises(ValueError) as e:
        deltac.run(f)
    assert done.stderr.strip() == f"deltac: error: {e.value}"
    assert "initial.beta = -2: allowed β > 0" in str(e.value)


def test_missing_run_file_is_an_os_error(tmp_path):
    with pytest.raises(OSError):
        deltac.run(pathlib.Path(tmp_path / "none.toml"))
