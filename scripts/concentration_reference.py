#!/usr/bin/env python3
"""Colossus reference values for the concentration-mass relations and NFW mass conversions of
the `virial` crate (crates/virial/src/concentration.rs, mass_definition.rs).

Writes two CSV files:
  * data/concentration_colossus.csv: c(M, z) for the models diemer19 (median statistic) and
    duffy08, in the mass definitions 200c, vir, 200m and 500c (the latter two are reached by
    Colossus's own iteration through an NFW conversion from the model's native 200c), for
    M = 1e8 ... 1e16 M_sun/h (one per decade), z in {0, 0.5, 1, 2, 4, 6, 10}, and three flat
    cosmologies: deltac's presets wmap7 and planck18 and one custom set. Rows where Colossus
    returns no concentration (its INVALID_CONCENTRATION, -1) are left out; rows outside a
    model's calibrated range (Colossus's mask) are kept, with calibrated = 0.
  * data/nfw_conversion_colossus.csv: mass_defs.changeMassDefinition with the NFW profile for
    a few (M, c, z, from, to).

Colossus settings, chosen so that its inputs are deltac's:
  * relspecies = False (no photons or neutrinos: deltac's background is matter + Lambda),
    flat = True (Omega_Lambda = 1 - Omega_m);
  * power spectrum 'eisenstein98' (the full EH98 fit with wiggles, like
    peaks::EisensteinHu with EhForm::Wiggles), normalised to sigma8 by Colossus itself;
  * Tcmb0 = 2.726 K, deltac's peaks::T_CMB_KELVIN, instead of Colossus's default 2.7255
    (only the EH98 transfer function sees T_CMB once relspecies = False; the default would
    move diemer19's c by up to 2.4e-4, duffy08 not at all);
  * Colossus's numerical resolution raised (COLOSSUS_NUMERICS below): with its defaults the
    sigma(R) integrals are done to a relative 3e-3 (scipy quad epsrel), the sigma(R) spline
    has 18 bins per unit of log10(log10 R range) and the D(z) spline 50 points in ln(1 + z).
    diemer19 takes n_eff from the derivative of that sigma spline and alpha_eff from the
    derivative of the D(z) spline; at default resolution these are off by up to 5e-3 in n_eff
    and 5e-4 in alpha_eff (compared with finite differences of Colossus's own exact sigma
    and D), which moves c by up to 1.1e-3. The model formulas, the G^-1 table (accurate to
    < 1e-5 here), delta_c and every other setting are Colossus's defaults (interpolation
    tables on, as its diemer19 needs the derivative of sigma(R)).

Usage: python3 scripts/concentration_reference.py  (from the repository root; needs colossus,
numpy and scipy, e.g. in a virtual environment).
       python3 scripts/concentration_reference.py --colossus-defaults DIR  writes the same
files into DIR with Colossus's default numerical resolution instead (for comparison).
"""
import os
import sys
import warnings

import numpy as np
from colossus import version as colossus_version
from colossus.cosmology import cosmology
from colossus.halo import concentration, mass_defs

T_CMB = 2.726
COSMOLOGIES = {
    # name: (Omega_m, Omega_b, h, sigma8, n_s), as cosmo::Cosmology's presets
    "wmap7": (0.27, 0.046, 0.7, 0.81, 0.97),
    "planck18": (0.3111, 0.02242 / 0.6766**2, 0.6766, 0.8102, 0.9665),
    "custom": (0.25, 0.04, 0.72, 0.9, 1.0),
}
# Cosmology attributes overriding Colossus's numerical defaults (3e-3, 18.0, 50).
COLOSSUS_NUMERICS = dict(accuracy_sigma=1e-7, R_Nbins_sigma=200.0, z_Nbins=500)
MODELS = ["diemer19", "duffy08"]
MDEFS = ["200c", "vir", "200m", "500c"]
REDSHIFTS = [0.0, 0.5, 1.0, 2.0, 4.0, 6.0, 10.0]
MASSES = [10.0**e for e in range(8, 17)]
CONVERSIONS = [
    # (M, c, z, from, to)
    (1e12, 8.0, 0.0, "200c", "vir"),
    (1e12, 8.0, 0.0, "200c", "200m"),
    (1e14, 4.0, 0.5, "vir", "200c"),
    (1e10, 15.0, 1.0, "200m", "500c"),
    (1e15, 3.0, 2.0, "200c", "200m"),
    (1e9, 20.0, 4.0, "500c", "vir"),
    (1e13, 1.5, 6.0, "vir", "200m"),
    (1e11, 40.0, 0.0, "200m", "200c"),
]


def set_cosmology(name, numerics=True):
    om, ob, h, s8, ns = COSMOLOGIES[name]
    params = dict(flat=True, H0=100.0 * h, Om0=om, Ob0=ob, sigma8=s8, ns=ns,
                  relspecies=False, Tcmb0=T_CMB)
    cosmo = cosmology.setCosmology("deltac_" + name, params=params, persistence="")
    if numerics:
        # Set before any table is built (they are built on first use).
        for key, value in COLOSSUS_NUMERICS.items():
            setattr(cosmo, key, value)
    return cosmo


def header(kind, columns, numerics=True):
    settings = (", ".join(f"{k} = {v}" for k, v in COLOSSUS_NUMERICS.items())
                if numerics else "Colossus's default numerical resolution")
    return [
        f"# {kind} from Colossus {colossus_version.__version__} (numpy {np.__version__}),",
        "# made by scripts/concentration_reference.py: flat, relspecies = False, power spectrum",
        f"# eisenstein98 normalised to sigma8 by Colossus, Tcmb0 = {T_CMB} K (deltac's EH98 value),",
        f"# numerics: {settings}; other settings Colossus defaults. Cosmologies (Omega_m, Omega_b, h, sigma8, n_s): "
        + "; ".join(f"{k} = {v}" for k, v in COSMOLOGIES.items()),
        "# units: M in M_sun/h; z redshift; c = R_Delta / r_s",
        "# columns: " + ",".join(columns),
    ]


def main():
    numerics = True
    out_dir = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "data")
    if len(sys.argv) == 3 and sys.argv[1] == "--colossus-defaults":
        numerics, out_dir = False, sys.argv[2]
    elif len(sys.argv) != 1:
        sys.exit(__doc__)
    rows = header("Concentration-mass relations c(M, z)",
                  ["cosmology", "model", "mdef", "z", "mass", "c", "calibrated"], numerics)
    rows[0] += " model diemer19 with statistic = 'median'"
    conv = header("NFW mass-definition conversions (mass_defs.changeMassDefinition, profile nfw)",
                  ["cosmology", "z", "mass_in", "c_in", "mdef_in", "mdef_out", "mass_out",
                   "c_out"], numerics)
    dropped = 0
    for name in COSMOLOGIES:
        set_cosmology(name, numerics)
        for model in MODELS:
            for mdef in MDEFS:
                for z in REDSHIFTS:
                    for m in MASSES:
                        with warnings.catch_warnings():
                            warnings.simplefilter("ignore")
                            c, ok = concentration.concentration(
                                m, mdef, z, model=model, range_return=True)
                        if not (c > 0.0):
                            dropped += 1
                            continue
                        rows.append(f"{name},{model},{mdef},{z:g},{m:.0e},{c:.10e},{int(ok)}")
        for m, c, z, mdef_in, mdef_out in CONVERSIONS:
            m2, _, c2 = mass_defs.changeMassDefinition(m, c, z, mdef_in, mdef_out)
            conv.append(f"{name},{z:g},{m:.0e},{c:g},{mdef_in},{mdef_out},{m2:.12e},{c2:.12e}")
    with open(os.path.join(out_dir, "concentration_colossus.csv"), "w") as out:
        out.write("\n".join(rows) + "\n")
    with open(os.path.join(out_dir, "nfw_conversion_colossus.csv"), "w") as out:
        out.write("\n".join(conv) + "\n")
    print(f"{len(rows) - 6} concentrations ({dropped} refused by Colossus), "
          f"{len(conv) - 6} conversions", file=sys.stderr)


if __name__ == "__main__":
    main()
