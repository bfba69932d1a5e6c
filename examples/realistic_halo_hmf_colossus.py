"""One realistic halo's Δ_c handed to hmf and to Colossus as their spherical-overdensity
definition (issue 19).

A 10¹⁴ M⊙/h BBKS peak collapsing today in Planck 2018 virializes into an NFW halo whose
concentration is the self-consistent Diemer & Joyce (2019) one at the halo's own Δ_c (a run
file with ``[final] concentration = "diemer19"``, Δ_c from the energy identity). That Δ_c
(over ρ_c) then defines the halo in hmf's mass function and in Colossus, and Colossus's own
NFW conversion takes the halo to 200c, where its c_200c is the relation's. Run from anywhere:

    python examples/realistic_halo_hmf_colossus.py
"""

from typing import Dict

import deltac

#: Planck 2018 as deltac's preset (flat, no radiation).
PLANCK18 = deltac.Cosmology.planck18()


def realistic_halo(mass: float, z: float) -> Dict[str, float]:
    """Δ_c and the self-consistent NFW halo of a peak of `mass` (M⊙/h) collapsing at `z`."""
    [point] = deltac.run({
        "cosmology": {"preset": "planck18"},
        "collapse": {"z_c": z, "method": "energy"},
        "initial": {"profile": "peak", "mass_msun_h": mass, "smoothing_mass_ratio": 1e-5,
                    "power_spectrum": "eisenstein-hu", "growth": "exact"},
        "final": {"profile": "nfw", "concentration": "diemer19"},
    })
    return point


def main() -> Dict[str, float]:
    from colossus.cosmology import cosmology
    from colossus.halo import mass_defs, profile_nfw, mass_so
    from hmf import MassFunction
    from hmf.halos import mass_definitions as md

    mass, z = 1e14, 0.0
    halo = realistic_halo(mass, z)
    dc = halo["delta_c"]
    p = PLANCK18
    cosmology.setCosmology("deltac-planck18", {
        "flat": True, "H0": 100 * p.h, "Om0": p.omega_m, "Ob0": p.omega_b,
        "sigma8": p.sigma8, "ns": p.n_s, "relspecies": False, "Tcmb0": 2.726})
    # Colossus: the halo's own definition is Δ_c over critical; its NFW conversion to 200c.
    own = f"{dc:.6f}c"
    m200, r200, c200 = mass_defs.changeMassDefinition(
        mass, halo["halo_concentration"], z, own, "200c", profile="nfw")
    radius_kpc = mass_so.M_to_R(mass, z, own)
    # hmf: the Watson mass function with the same Δ_c, relative to Δ = 178 over the mean.
    common = dict(z=z, hmf_model="Watson", transfer_model="EH", sigma_8=p.sigma8, n=p.n_s,
                  cosmo_params={"Om0": p.omega_m, "H0": 100 * p.h, "Ob0": p.omega_b},
                  Mmin=13.9, Mmax=14.1, dlog10m=0.1)
    so = MassFunction(mdef_model=md.SOCritical, mdef_params={"overdensity": dc}, **common)
    ref = MassFunction(mdef_model=md.SOMean, mdef_params={"overdensity": 178}, **common)
    result = {
        "delta_c": dc,
        "inside_turnaround": halo["inside_turnaround"] == "yes",
        "concentration": halo["halo_concentration"],
        "c200c_deltac": halo["concentration_200c"],
        "c200c_colossus": c200,
        "m200c_deltac": halo["mass_200c_msun_h"],
        "m200c_colossus": m200,
        "r_vir_kpc_h": radius_kpc,
        "watson_ratio_hmf": float(so.fsigma[1] / ref.fsigma[1]),
        "sigma_hmf": float(so.sigma[1]),
        "mass_hmf": float(so.m[1]),
    }
    for k, v in result.items():
        print(f"{k:>18}: {v}")
    return result


if __name__ == "__main__":
    main()
