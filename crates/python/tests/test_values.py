"""Cosmologies, profiles, shell settings and results are values: immutable, equal and hashed
by value, pickled and copied; results go through multiprocessing (fork and spawn) and convert
to dicts, pandas and xarray. Every numeric argument broadcasts as NumPy does."""

import copy
import multiprocessing
import pickle

import numpy as np
import pytest

import deltac
from conftest import require

W = deltac.Cosmology.wmap7()

VALUES = [
    W,
    deltac.Cosmology(omega_m=0.3, sigma8=0.8),
    deltac.Cosmology.eds(),
    deltac.PowerLaw(1.0),
    deltac.PowerLaw(2.0, 1.3),
    deltac.PowerLaw(np.array([1.0, 2.0]), 1.3),
    deltac.TopHat(),
    deltac.Peak(1e12, smoothing_ratio=1e-5),
    deltac.Peak([1e12, 1e13], smoothing_mass=1e7, growth="exact", k_max=100.0),
    deltac.TableProfile(np.linspace(0, 1, 5), 1.0 + 0.2 * (1 - np.linspace(0, 1, 5) ** 2)),
    deltac.NFW(5.0),
    deltac.NFW([4.0, 8.0]),
    deltac.NFW("diemer19"),
    deltac.Einasto(0.18, 5.0),
    deltac.Hernquist(4.0),
    deltac.TopHatHalo(),
    deltac.TableHalo(np.geomspace(1e-3, 1, 30), 1 / np.geomspace(1e-3, 1, 30) ** 2),
    deltac.Shells(count=300, safety=3e-3),
    deltac.Shells(count=300, safety=3e-3, start="early"),
]


@pytest.mark.parametrize("value", VALUES, ids=[repr(v)[:40] for v in VALUES])
def test_values_are_equal_hashable_picklable_and_immutable(value):
    again = pickle.loads(pickle.dumps(value))
    assert again == value and type(again) is type(value)
    assert copy.deepcopy(value) == value and copy.copy(value) == value
    if not isinstance(value, deltac.Shells):
        assert hash(again) == hash(value)
        assert len({value, again}) == 1
    with pytest.raises(AttributeError):
        value.omega_m = 0.3  # the silent wrong number of a mutable cosmology cannot happen


def test_equal_parameters_are_equal_values_and_others_are_not():
    assert deltac.NFW(5) == deltac.NFW(5.0)
    assert deltac.NFW(5.0) != deltac.NFW(5.1)
    assert deltac.NFW(5.0) != deltac.Hernquist(5.0)
    assert deltac.PowerLaw(1.0) != deltac.PowerLaw(1.0, 1.479)
    assert deltac.Cosmology(omega_m=0.27) == W  # the preset's own values
    assert deltac.Cosmology(omega_m=0.3) != W
    assert deltac.Peak(1e12, smoothing_ratio=1e-5) != deltac.Peak(1e12, smoothing_mass=1e7)


def test_a_collapse_pickles_and_crosses_processes():
    c = deltac.collapse(W, np.array([0.0, 1.0]), deltac.PowerLaw(1.0, 1.2), deltac.NFW(5.0))
    again = pickle.loads(pickle.dumps(c))
    assert again == c
    assert np.array_equal(again.delta_c, c.delta_c)
    assert again.stage == "virial" and again.shape == [2]
    scalar = deltac.collapse(W, 0.0, deltac.PowerLaw(1.0, 1.2), deltac.NFW(5.0))
    assert copy.deepcopy(scalar).as_dict() == scalar.as_dict()


def _delta_c_of(c):
    """A worker of the multiprocessing test: an array call and a Collapse back."""
    z = np.array([0.0, 0.5, 1.0])
    return (deltac.delta_c(W, z, deltac.PowerLaw(1.0, 1.2), deltac.NFW(c)),
            deltac.collapse(W, 0.0, deltac.PowerLaw(1.0, 1.2), deltac.NFW(c)))


@pytest.mark.parametrize("method", ["fork", "spawn"])
def test_multiprocessing_after_an_array_call_in_the_parent(method):
    """The parent's array call starts its thread pool; a forked child, which has none of the
    parent's threads, must build its own rather than wait forever (the pool's timeout turns
    a hang into a failure)."""
    if method not in multiprocessing.get_all_start_methods():
        pytest.skip(f"{method} is not available here")
    want = [_delta_c_of(c) for c in (4.0, 8.0)]
    ctx = multiprocessing.get_context(method)
    with ctx.Pool(2) as pool:
        got = pool.map_async(_delta_c_of, [4.0, 8.0]).get(timeout=120)
    for (dc, col), (wdc, wcol) in zip(got, want):
        assert np.array_equal(dc, wdc)
        assert col == wcol


def test_every_numeric_argument_broadcasts():
    """z_c (3, 1) × β (1, 2) × c (2,): shape (3, 2), each element its scalar call."""
    z = np.array([[0.0], [0.5], [1.0]])
    beta = np.array([[1.0, 2.0]])
    c = np.array([4.0, 8.0])
    got = deltac.delta_c(W, z, deltac.PowerLaw(beta, 1.2), deltac.NFW(c))
    assert got.shape == (3, 2)
    for i in range(3):
        for j in range(2):
            one = deltac.delta_c(W, float(z[i, 0]), deltac.PowerLaw(float(beta[0, j]), 1.2),
                                 deltac.NFW(float(c[j])))
            assert one.hex() == float(got[i, j]).hex()
    # Einasto's α and the central ratio broadcast too; lists are arrays.
    e = deltac.delta_c(W, 0.0, deltac.PowerLaw(1.0, [1.1, 1.2, 1.3]), deltac.Einasto([0.15, 0.2, 0.25], 5.0))
    assert e.shape == (3,)
    assert deltac.delta_c(W, np.zeros((0, 2)), deltac.TopHat(), deltac.TopHatHalo()).shape == (0, 2)


def test_masses_broadcast_for_peaks_and_realistic_halos():
    masses = np.array([1e14, 1e15])
    halos = deltac.realistic(deltac.Cosmology.planck18(), masses, 0.0)
    assert halos.shape == [2] and halos.delta_c.shape == (2,)
    for i, m in enumerate(masses):
        one = deltac.realistic(deltac.Cosmology.planck18(), float(m), 0.0)
        assert one.delta_c.hex() == float(halos.delta_c[i]).hex()
        assert one.concentration_200c == halos.concentration_200c[i]
    peaks = deltac.delta_c(W, 0.0, deltac.Peak(masses, smoothing_ratio=1e-5), deltac.NFW(5.0))
    assert peaks.shape == (2,) and np.all(np.isfinite(peaks))


def test_collapse_columns_are_typed_and_convert():
    c = deltac.collapse(W, [0.0, 1.0], deltac.PowerLaw(1.0, 1.2), deltac.NFW(5.0))
    assert c.delta_c.dtype == np.float64 and c.method.tolist() == ["analytic", "analytic"]
    assert c.nu is None and c.steps is None  # not a peak, no shell code
    d = c.as_dict()
    assert "nu" not in d and np.array_equal(d["delta_c"], c.delta_c)
    s = deltac.collapse(W, 0.0, deltac.PowerLaw(1.0, 3.0), deltac.NFW(5.0), method="shells",
                        shells=deltac.Shells(count=100, safety=3e-3))
    assert isinstance(s.energy_ok, bool) and isinstance(s.steps, int) and s.steps > 0
    # a crossing profile at 100 shells has the paper's t₀: auto takes it, "early" does not,
    # and the CLI's shells.start gives the same run (test_identity compares whole runs)
    assert s.shell_start == "bounce"
    e = deltac.collapse(W, 0.0, deltac.PowerLaw(1.0, 3.0), method="shells", stage="turnaround",
                        shells=deltac.Shells(count=100, safety=3e-3, start="early"))
    # the early start adds the expansion from a = 10⁻³ to the steps from t₀ (shellsim's
    # the_step_does_not_depend_on_the_start: its step has the same length after t₀)
    assert e.shell_start == "early" and s.steps < e.steps < 1.5 * s.steps
    # the identity's Δ_c beside the shells': their difference is the run's own error, split
    # exactly into the mass bins' and the time step's (issue 19)
    assert abs(s.delta_c / s.delta_c_identity - 1) < 0.05
    assert s.delta_c_extrapolated == pytest.approx(s.delta_c_identity, rel=1e-12)
    assert s.delta_c_error_shells + s.delta_c_error_safety == pytest.approx(
        s.delta_c - s.delta_c_identity, rel=1e-9)
    assert s.delta_c_error == abs(s.delta_c_error_shells) + abs(s.delta_c_error_safety)
    pd, xr = require("pandas", "xarray")
    frame = c.to_pandas()
    assert isinstance(frame, pd.DataFrame) and len(frame) == 2
    assert frame["delta_c"].tolist() == c.delta_c.tolist()
    ds = c.to_xarray()
    assert isinstance(ds, xr.Dataset) and ds["delta_c"].shape == (2,)


def test_stages_stop_early_and_say_so():
    t = deltac.collapse(W, 0.0, deltac.PowerLaw(1.0, 2.5), stage="turnaround", method="energy")
    assert t.stage == "turnaround" and t.binding > 0 and t.delta_c is None
    p = deltac.collapse(W, 0.0, deltac.Peak(1e12, smoothing_ratio=1e-5), stage="profile")
    assert p.stage == "profile" and p.nu > 0 and p.binding is None


def test_threads_do_not_change_a_number():
    z = np.linspace(0.0, 2.0, 7)
    one = deltac.delta_c(W, z, deltac.PowerLaw(1.0, 1.2), deltac.NFW(5.0), threads=1)
    two = deltac.delta_c(W, z, deltac.PowerLaw(1.0, 1.2), deltac.NFW(5.0), threads=2)
    assert [v.hex() for v in one.tolist()] == [v.hex() for v in two.tolist()]
    assert deltac.default_threads() >= 1


def test_shell_runs_are_estimated_and_capped_before_they_run():
    """The estimate counts the shell runs a call makes (one per element that crosses; none
    where the identity or the mapping answers) and grows with the shell count; a cap below
    it refuses the call, a cap above it lets the same call run."""
    crossing = deltac.PowerLaw(1.0, [2.0, 3.0, 4.0])
    seconds, runs = deltac.estimate_cost(W, 0.0, crossing, shells=deltac.Shells(count=200))
    assert runs == 3 and seconds > 0
    more, _ = deltac.estimate_cost(W, 0.0, crossing, shells=deltac.Shells(count=2000))
    assert more > seconds
    assert deltac.estimate_cost(W, 0.0, crossing, method="energy") == (0.0, 0)
    one = deltac.PowerLaw(1.0, 2.0)
    small = deltac.Shells(count=100, safety=3e-3)
    cost, _ = deltac.estimate_cost(W, 0.0, one, shells=small)
    with pytest.raises(ValueError, match="estimated cost"):
        deltac.delta_c(W, 0.0, one, deltac.NFW(5.0), method="shells", shells=small,
                       max_cost=cost / 2)
    assert deltac.delta_c(W, 0.0, one, deltac.NFW(5.0), method="shells", shells=small,
                          max_cost=cost * 2) > 0
