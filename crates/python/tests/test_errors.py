"""Every bad input raises one exception naming the argument as the caller wrote it (and, in
an array, the element), the value in its shortest form and what is allowed: ValueError for
a value, CollapseError (a ValueError) for a collapse without an answer, TypeError for a type,
chosen by the kind of error, never by its text. Run files keep the CLI's messages."""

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
    return lambda: deltac.Shells(**kw)


VALUE_ERRORS = [
    # Cosmology
    (lambda: deltac.Cosmology(omega_m=0.0), "omega_m = 0: allowed 0 < Ω_m ≤ 10"),
    (lambda: deltac.Cosmology(omega_lambda=float("inf")), "omega_lambda = inf"),
    (lambda: deltac.Cosmology(h=-0.7), "h = -0.7: allowed 0.1 ≤ h ≤ 2"),
    (lambda: deltac.Cosmology(omega_b=0.3), "omega_b = 0.3: allowed 0 ≤ Ω_b < Ω_m = 0.27"),
    (lambda: deltac.Cosmology(sigma8=0.0), "sigma8 = 0: allowed 0 < σ8 ≤ 5"),
    (lambda: deltac.Cosmology(n_s=float("nan")), "n_s = NaN: allowed 0 ≤ n_s ≤ 2"),
    (lambda: deltac.Cosmology(omega_m=1e308), "omega_m = 1e308: allowed 0 < Ω_m ≤ 10"),
    (lambda: deltac.Cosmology(preset="wmap9"), 'preset = "wmap9": one of "wmap7", "eds", "planck18"'),
    (lambda: deltac.Cosmology(omega_m=0.3, omega_lambda=3.0), "omega_m = 0.3, omega_lambda = 3: "),
    # the call
    (dc(z_c=-1.0), "z_c = -1: allowed z_c ≥ 0"),
    (dc(z_c=np.array([0.0, float("nan")])), "z_c[1] = NaN: allowed z_c ≥ 0"),
    (dc(z_c=np.array([[0.0, 1.0], [2.0, -3.0]])), "z_c[1, 1] = -3: allowed z_c ≥ 0"),
    (dc(method="numeric"), 'method = "numeric": one of "auto", "energy", "analytic", "shells"'),
    (dc(seed="guess"), 'seed = "guess": one of "exact", "fit"'),
    (dc(reference="virial"), 'reference = "virial": one of "critical", "mean"'),
    (dc(threads=0), "threads = 0: allowed a whole number from 1 to 4096"),
    (dc(z_c=np.zeros(3), final=deltac.NFW(np.ones(2) * 5)), "z_c of shape [3] and concentration of shape [2] do not broadcast"),
    # initial profiles
    (lambda: deltac.PowerLaw(-1.0), "beta = -1: allowed β > 0"),
    (lambda: deltac.PowerLaw([1.0, 2.0, -1.0]), "beta[2] = -1: allowed β > 0"),
    (lambda: deltac.PowerLaw(1.0, 0.5), "central_ratio = 0.5: allowed δ̄_i(0)/δ̄_i(R_i) ≥ 1"),
    (lambda: deltac.PowerLaw(1.0, "min"), 'central_ratio = "min": one of "max"'),
    (lambda: deltac.Peak(-1e12, smoothing_ratio=1e-5), "mass = -1e12: allowed M > 0"),
    (lambda: deltac.Peak(1e12), "smoothing_mass, smoothing_ratio: a peak needs one"),
    (lambda: deltac.Peak(1e12, smoothing_mass=1e7, smoothing_ratio=1e-5), "give one, not both"),
    (lambda: deltac.Peak(1e12, smoothing_ratio=2.0), "smoothing_ratio = 2: allowed 0 < M_f/M < 1"),
    (lambda: deltac.Peak(1e12, smoothing_mass=-5.0), "smoothing_mass = -5: allowed M_f > 0"),
    (lambda: deltac.Peak(1e12, smoothing_ratio=1e-12), "smoothing_ratio = 1e-12: allowed M_f/M ≥ 1e-10"),
    (lambda: deltac.Peak(1e12, smoothing_ratio=1e-5, k_max=0.0), "k_max = 0: allowed k_max > 0"),
    (lambda: deltac.Peak(1e12, smoothing_ratio=1e-5, growth="linear"), 'growth = "linear": one of'),
    (lambda: deltac.TableProfile([0.0, 0.5, 1.0], [2.0, 1.5, 1.0]), "TableProfile(x, shape): "),
    # final profiles
    (lambda: deltac.NFW(0.0), "concentration = 0: allowed 0 < c ≤ 100"),
    (lambda: deltac.NFW("diemer"), 'concentration = "diemer": one of "diemer19", "duffy08"'),
    (lambda: deltac.Hernquist(-2.0), "concentration = -2: allowed 0 < c ≤ 100"),
    (lambda: deltac.Einasto(0.0, 5.0), "alpha = 0: allowed 0.05 ≤ α ≤ 1"),
    (lambda: deltac.Einasto([0.2, 0.3], [[5.0], [200.0]]), "concentration[1, 0] = 200: allowed 0 < c ≤ 100"),
    (lambda: deltac.TableHalo([0.0, 1.0], [1.0, 1.0]), "TableHalo(w, density): "),
    (lambda: deltac.NFW(1000.0), "concentration = 1000: allowed 0 < c ≤ 100"),
    (dc(final=deltac.NFW("diemer19")), "needs a Peak initial profile"),
    # Shells
    (shells(count=1), "count = 1: allowed a whole N_shells ≥ 2"),
    (shells(safety=0.0), "safety = 0: allowed 1e-7 ≤ c ≤ 0.1"),
    (shells(safety_v=-1.0), "safety_v = -1: allowed 1e-7 ≤ c ≤ 0.1"),
    (shells(inner_radius=1.5), "inner_radius = 1.5: allowed 1e-4 ≤ r_in ≤ 0.1"),
    (shells(softening=0.5), "softening = 0.5: allowed 0 ≤ w ≤ inner_radius"),
    (shells(softening=1e-4, steps="block"), 'softening = 0.0001: softening needs steps = "global"'),
    (shells(crossing_steps=0.0), "crossing_steps = 0: allowed 0 < n_cross ≤ 1024"),
    (shells(epsilon=0.0), "epsilon = 0: allowed 0 < ε ≤ 1e-3"),
    (shells(energy_tolerance=0.0), "energy_tolerance = 0: allowed 0 < tolerance ≤ 1"),
    (shells(epsilon=1e300), "epsilon = 1e300: allowed 0 < ε ≤ 1e-3"),
    (shells(steps="leapfrog"), 'steps = "leapfrog": one of "global", "block"'),
    (shells(start="late"), 'start = "late": one of "auto", "t0", "early"'),
    # the shell code's bound on the central ratio depends on the method: checked by the call
    (dc(initial=deltac.PowerLaw(1.0, [3.0, 150.0]), method="shells"), "central_ratio[1] = 150: the shell code runs central ratios ≤ 100"),
    # a call whose shell runs are estimated above the cap is refused before any runs
    (dc(initial=deltac.PowerLaw(1.0, 3.0), method="shells", shells=deltac.Shells(count=10**6)),
     "estimated cost = "),
    (dc(max_cost=0.0), "max_cost = 0: allowed CPU seconds > 0"),
    # helpers
    (lambda: deltac.growth(W, -1.0), "z = -1: allowed −1 < z < ∞"),
    # a huge value is echoed in its shortest form, not in 301 digits
    (lambda: deltac.growth(W, -1e300), "z = -1e300: allowed −1 < z < ∞"),
    (lambda: deltac.growth(W, [0.0, 1.0, -2.0]), "z[2] = -2: allowed −1 < z < ∞"),
    (lambda: deltac.watson_rescaling(W, -5.0, 1.0, 0.0), "delta"),
    (lambda: deltac.watson_rescaling(W, 200.0, 0.0, 0.0), "sigma"),
    (lambda: deltac.top_hat_delta_c(W, -0.5), "z = -0.5: allowed z ≥ 0"),
    (lambda: deltac.no_crossing_limit(W, [0.0, -0.5]), "z_c[1] = -0.5: allowed z_c ≥ 0"),
    (lambda: deltac.bryan_norman(deltac.Cosmology(omega_lambda=0.5), 0.0), "bryan_norman (z = 0): not defined"),
    (lambda: deltac.concentration(W, 1e12, 0.0, model="bullock01"), 'model = "bullock01": one of'),
    (lambda: deltac.concentration(W, 1e12, 0.0, mdef="200x"), 'mdef = "200x"'),
    (lambda: deltac.realistic(W, -1e12, 0.0), "mass = -1e12: allowed M > 0"),
    (lambda: deltac.realistic(W, 1e12, 0.0, outside="drop"), 'outside = "drop": one of "nan", "raise", "keep"'),
    # run(dict) with the run-file schema: the CLI's words, run-file keys
    (lambda: deltac.run({"initial": {"profile": "power-law", "beta": 1, "slope": 2}}), "key `initial.slope` = 2: unknown field `slope`"),
    (lambda: deltac.run({"intial": {}}), "unknown field `intial`"),
    (lambda: deltac.run({"initial": {}}), "initial.profile = (missing): required"),
    (lambda: deltac.run({"initial": {"profile": "power-law", "beta": "one"}}), "initial.beta"),
]


@pytest.mark.parametrize("call,message", VALUE_ERRORS, ids=[m[:40] for _, m in VALUE_ERRORS])
def test_bad_value_raises_value_error_naming_it(call, message):
    with pytest.raises(ValueError) as e:
        call()
    text = str(e.value)
    assert message in text, text
    assert "\n" not in text
    # Arguments are named as the caller wrote them, never by a run-file key (run files keep
    # the CLI's keys).
    if "`" not in message and not message.startswith("initial."):
        assert not any(k in text for k in ("cosmology.", "collapse.", "initial.", "final.", "shells.")), text


COLLAPSE_ERRORS = [
    # a huge value is echoed in its shortest form through every crate's message, not in 301
    # digits
    (dc(z_c=1e300), "no upper seed for z_c = 1e300, t_c = 0"),
    # the analytic mapping refuses shells that cross before turn-around
    (dc(initial=deltac.PowerLaw(1.0, 3.0), method="analytic"), "analytic collapse"),
    (lambda: deltac.realistic(W, 1e10, 0.0, outside="raise"), "no self-consistent concentration"),
    (lambda: deltac.realistic(deltac.Cosmology.planck18(), 1e13, 0.0, outside="raise"),
     "virializes beyond its turn-around radius"),
]


@pytest.mark.parametrize("call,message", COLLAPSE_ERRORS, ids=[m for _, m in COLLAPSE_ERRORS])
def test_a_collapse_without_an_answer_is_a_collapse_error(call, message):
    with pytest.raises(deltac.CollapseError) as e:
        call()
    assert message in str(e.value), str(e.value)
    assert isinstance(e.value, ValueError)


TYPE_ERRORS = [
    (lambda: deltac.PowerLaw("two"), "beta"),
    (lambda: deltac.PowerLaw(True), "beta"),
    (lambda: deltac.NFW(None), "concentration"),
    (lambda: deltac.NFW(["a", "b"]), "concentration"),
    (lambda: deltac.Cosmology(h="0.7"), "h"),
    (lambda: deltac.Cosmology(h=np.array([0.7, 0.8])), "h"),
    (lambda: deltac.Peak(1e12, smoothing_ratio=1e-5, growth=3), "growth"),
    (lambda: deltac.Shells(count="many"), "count"),
    (dc(z_c="zero"), "z_c"),
    (dc(z_c=None), "z_c"),
    (dc(cosmology="wmap7"), "cosmology"),
    (dc(initial=HALO), "initial"),
    (dc(final=TH), "final"),
    (dc(shells=[("count", 2)]), "shells"),
    (lambda: deltac.run(42), "config"),
    (lambda: deltac.TableProfile([[0.0, 1.0]], [1.0]), "x"),
]


@pytest.mark.parametrize("call,name", TYPE_ERRORS, ids=[n for _, n in TYPE_ERRORS])
def test_wrong_type_raises_type_error_naming_it(call, name):
    with pytest.raises(TypeError) as e:
        call()
    assert str(e.value).startswith(name), str(e.value)


def test_missing_power_spectrum_file_is_a_file_not_found_error():
    with pytest.raises(FileNotFoundError) as e:
        deltac.Peak(1e12, smoothing_ratio=1e-5, power_spectrum="no-such.dat")
    assert 'power_spectrum = "no-such.dat": no such file' in str(e.value)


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
