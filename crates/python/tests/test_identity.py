"""Python results equal `deltac run` results bit for bit (issue 10): a mixed run file with
analytic points, energy-identity points, shell-code points (reduced resolution: 300 shells,
safety 3e-3, as the CLI's own end-to-end tests) and a peak, through every entry point of the
package. `deltac.run` goes through the CLI's run-file layer; `delta_c`, `collapse` and the
vectorised calls build the library's types directly, so their agreement is that of two
front ends on one library."""

import json

import numpy as np
import pytest

import deltac
from conftest import assert_same_points, csv_bytes, require, run_cli, same_bits, toml_text

#: Reduced shell resolution of the CLI's end-to-end tests (crates/cli/tests/common).
SHELL_KEYS = {"count": 300, "safety": 3e-3}
SHELLS = deltac.Shells(**SHELL_KEYS)

MIXED = {
    "cosmology": {"preset": "wmap7"},
    "collapse": {"z_c": [0.0, 1.0], "seed": "exact", "method": ["auto", "shells"]},
    "initial": {
        "profile": ["power-law", "peak"],
        # 1.2 is below the no-crossing limit (auto: the mapping splits B), 2.5 above it
        # (auto: the energy identity alone).
        "beta": [1.0, 3.0],
        "central_ratio": [1.2, 2.5],
        "mass_msun_h": 1e12,
        "smoothing_mass_ratio": 1e-5,
        "power_spectrum": "eisenstein-hu",
    },
    "final": {"profile": ["nfw", "einasto"], "concentration": 5.0, "alpha": 0.18},
    "shells": dict(SHELL_KEYS),
}


@pytest.fixture(scope="module")
def mixed(tmp_path_factory, cli):
    d = tmp_path_factory.mktemp("mixed")
    f = d / "mixed.toml"
    f.write_text(toml_text(MIXED), encoding="utf-8")
    return f, run_cli(cli, f, d / "cli")


def test_the_mixed_file_has_analytic_energy_shell_and_peak_points(mixed):
    _, points = mixed
    methods = {(p["initial_profile"], p["method"]) for p in points}
    assert ("power-law", "analytic") in methods
    assert ("power-law", "energy") in methods
    assert ("power-law", "shells") in methods
    assert any(p["initial_profile"] == "peak" and p["nu"] is not None for p in points)
    assert len(points) == 2 * 2 * (4 + 1) * 2


def test_run_of_the_file_is_bit_identical(mixed):
    f, points = mixed
    assert_same_points(deltac.run(str(f)), points)


def test_run_of_the_dict_is_bit_identical(mixed):
    _, points = mixed
    assert_same_points(deltac.run(MIXED), points)


def test_run_with_out_writes_the_cli_run_directory(mixed, tmp_path):
    f, points = mixed
    got = deltac.run(MIXED, out=tmp_path / "py")
    assert_same_points(got, points)
    for name in ("resolved.toml", "results.json", "results.csv", "results.parquet"):
        assert (tmp_path / "py" / name).is_file(), name
    # The CSV and the Parquet table are the CLI's byte for byte (they name no directory).
    for name in ("results.csv", "results.parquet"):
        assert csv_bytes(tmp_path / "py" / name) == csv_bytes(f.parent / "cli" / name), name


def test_results_parquet_reads_in_pandas_as_results_json(mixed):
    """results.parquet is results.json's table with typed columns: every number bit for bit,
    every name, every null where the JSON has null (concentration too: no relation here)."""
    f, points = mixed
    pd, _ = require("pandas", "pyarrow")
    frame = pd.read_parquet(f.parent / "cli" / "results.parquet")
    assert list(frame.columns) == list(points[0])
    assert len(frame) == len(points)
    for i, p in enumerate(points):
        for k, v in p.items():
            cell = frame[k].iloc[i]
            if v is None:
                assert pd.isna(cell), (i, k, cell)
            elif isinstance(v, float):
                assert float(cell).hex() == v.hex(), (i, k, cell, v)
            else:
                assert cell == v, (i, k, cell, v)


def _objects(p):
    """The Python objects of one results.json point."""
    cosmo = deltac.Cosmology(preset=p["preset"])
    if p["initial_profile"] == "power-law":
        initial = deltac.PowerLaw(p["beta"], p["central_ratio"])
    else:
        initial = deltac.Peak(p["mass_msun_h"], smoothing_ratio=p["smoothing_mass_ratio"],
                              power_spectrum=p["power_spectrum"], growth=p["growth"])
    if p["final_profile"] == "nfw":
        final = deltac.NFW(p["concentration"])
    else:
        final = deltac.Einasto(p["alpha"], p["concentration"])
    return cosmo, initial, final


#: Collapse columns whose results.json column says yes/no.
YES_NO = ("energy_ok", "inside_turnaround")


def assert_collapse_is_the_point(got, p):
    """A Collapse's columns are the results.json point's, bit for bit: every column it has is
    one of the point's, and every output of the point it knows is there."""
    assert set(got) <= set(p), set(got) - set(p)
    for name in deltac.Collapse.columns:
        if p.get(name) is not None:
            assert name in got, name
    for k, v in got.items():
        want = p[k]
        if k in YES_NO:
            assert v == (want == "yes"), k
        else:
            assert same_bits(v, want), (k, v, want)


def test_collapse_and_delta_c_are_bit_identical(mixed):
    _, points = mixed
    for p in points:
        cosmo, initial, final = _objects(p)
        method = p["method_requested"]
        result = deltac.collapse(cosmo, p["z_c"], initial, final, method=method, shells=SHELLS)
        assert result.stage == "virial"
        assert_collapse_is_the_point(result.as_dict(), p)
        dc = deltac.delta_c(cosmo, p["z_c"], initial, final, method=method, shells=SHELLS)
        assert dc.hex() == p["delta_c"].hex()
        mean = deltac.delta_c(cosmo, p["z_c"], initial, final, method=method, shells=SHELLS,
                              reference="mean")
        assert mean.hex() == p["delta_c_mean"].hex()


def test_a_vectorised_call_is_each_scalar_call(mixed):
    """The analytic points over (z_c, β, C, c) as one broadcast call: every element is the
    CLI's point, bit for bit (the shared contexts and mappings change no number)."""
    _, points = mixed
    pl = [p for p in points if p["initial_profile"] == "power-law" and p["final_profile"] == "nfw"
          and p["method_requested"] == "auto"]
    z = np.array(sorted({p["z_c"] for p in pl}))[:, None, None]
    beta = np.array([1.0, 3.0])[:, None]
    ratio = np.array([1.2, 2.5])
    got = deltac.collapse(deltac.Cosmology.wmap7(), z, deltac.PowerLaw(beta, ratio),
                          deltac.NFW(5.0))
    assert got.shape == [2, 2, 2]
    assert len(pl) == 8
    for p in pl:
        i = int(np.flatnonzero(z[:, 0, 0] == p["z_c"])[0])
        j = int(np.flatnonzero(beta[:, 0] == p["beta"])[0])
        k = int(np.flatnonzero(ratio == p["central_ratio"])[0])
        assert float(got.delta_c[i, j, k]).hex() == p["delta_c"].hex()
        assert float(got.binding[i, j, k]).hex() == p["binding"].hex()
        assert got.method[i, j, k] == p["method"]


def test_array_z_c_broadcasts_and_matches_scalars(mixed):
    _, points = mixed
    p = next(q for q in points if q["method"] == "analytic")
    cosmo, initial, final = _objects(p)
    z = np.array([[1.0, 0.0, 1.0], [0.0, 0.0, 1.0]])
    got = deltac.delta_c(cosmo, z, initial, final)
    assert got.shape == z.shape
    by_z = {q["z_c"]: q["delta_c"] for q in points
            if all(q[k] == p[k] for k in ("initial_profile", "beta", "central_ratio",
                                             "final_profile", "method_requested"))}
    for zz, v in zip(z.ravel(), got.ravel()):
        assert float(v).hex() == by_z[zz].hex()
    assert deltac.delta_c(cosmo, np.zeros((0, 2)), initial, final).shape == (0, 2)


def test_the_paper_nu_table_is_bit_identical(repo, cli, tmp_path):
    """runs/tab_nu_table.toml (96 ν solves on the CAMB spectrum) through Python and the CLI."""
    f = repo / "runs" / "tab_nu_table.toml"
    assert_same_points(deltac.run(f), run_cli(cli, f, tmp_path / "cli"))


def test_results_are_json_serialisable(mixed):
    _, points = mixed
    assert_same_points(json.loads(json.dumps(deltac.run(MIXED))), points)


def test_in_memory_tables_equal_the_cli_reading_csv_files(cli, tmp_path):
    """TableProfile/TableHalo built from arrays give the CLI's numbers for the same points
    read from CSV files (only the file-name columns differ: the arrays have none)."""
    x = np.linspace(0.0, 1.0, 21)
    shape = 1.0 + 0.3 * (1.0 - x ** 2)
    w = np.geomspace(1e-3, 1.0, 40)
    density = 1.0 / (5.0 * w * (1.0 + 5.0 * w) ** 2)
    for name, (a, b) in {"initial.csv": (x, shape), "final.csv": (w, density)}.items():
        rows = "\n".join(f"{p!r},{q!r}" for p, q in zip(a.tolist(), b.tolist()))
        (tmp_path / name).write_text("a,b\n" + rows + "\n")
    f = tmp_path / "tables.toml"
    f.write_text(toml_text({
        "collapse": {"z_c": [0.0, 2.0], "method": "analytic"},
        "initial": {"profile": "table", "file": "initial.csv"},
        "final": {"profile": "table", "file": "final.csv"},
    }))
    want = run_cli(cli, f, tmp_path / "cli")
    profile, halo = deltac.TableProfile(x, shape), deltac.TableHalo(w, density)
    for p in want:
        got = deltac.collapse(deltac.Cosmology(), p["z_c"], profile, halo, method="analytic")
        assert_collapse_is_the_point(got.as_dict(), p)
