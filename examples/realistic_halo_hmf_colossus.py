"""One realistic halo's Δ_c handed to hmf and to Colossus as their spherical-overdensity
definition (issue 19).

A 10¹⁴ M⊙/h BBKS peak collapsing today in Planck 2018 virializes into an NFW halo whose
concentration is the self-consistent Diemer & Joyce (2019) one at the halo's own Δ_c
(``deltac.realistic``, Δ_c from the energy identity). That Δ_c
(over ρ_c) then defines the halo in hmf's mass function, and Colossus's own NFW profile,
built from deltac's M_200c and c_200c, holds the halo's mass M inside the radius where its
mean density is Δ_c ρ_c, at the halo's own concentration. Run from anywhere:

    python examples/realistic_halo_hmf_colossus.py
"""

from typing import Dict, Union

import deltac

#: Planck 2018 as deltac's preset (flat, no radiation).
PLANCK18 = deltac.Cosmology.planck18()


def main() -> Dict[str, Union[float, bool]]:
    from colossus.cosmology import cosmology
    import numpy as np
    from colossus.halo import profile_nfw
    from hmf import MassFunction
    from hmf.halos import mass_definitions as md

    mass, z = 1e14, 0.0
    halo = deltac.realistic(PLANCK18, mass, z)
    dc = halo.delta_c
    p = PLANCK18
    cosmology.setCosmology("deltac-planck18", {
        "flat": True, "H0": 100 * p.h, "Om0": p.omega_m, "Ob0": p.omega_b,
        "sigma8": p.sigma8, "ns": p.n_s, "relspecies": False, "Tcmb0": 2.726})
    # Colossus: the NFW profile of deltac's (M_200c, c_200c); Colossus's mass definitions
    # take integer Δ only, so the halo's own radius (mean density Δ_c ρ_c) is found here.
    col = cosmology.getCurrent()
    nfw = profile_nfw.NFWProfile(M=halo.mass_200c_msun_h, c=halo.concentration_200c, z=z,
                                 mdef="200c")
    r_vir = (3.0 * mass / (4.0 * np.pi * dc * col.rho_c(z))) ** (1.0 / 3.0)  # kpc/h, physical
    # hmf: the Watson mass function with the same Δ_c, relative to Δ = 178 over the mean.
    common = dict(z=z, hmf_model="Watson", transfer_model="EH", sigma_8=p.sigma8, n=p.n_s,
                  cosmo_params={"Om0": p.omega_m, "H0": 100 * p.h, "Ob0": p.omega_b},
                  Mmin=13.9, Mmax=14.1, dlog10m=0.1)
    so = MassFunction(mdef_model=md.SOCritical, mdef_params={"overdensity": dc}, **common)
    ref = MassFunction(mdef_model=md.SOMean, mdef_params={"overdensity": 178}, **common)
    result = {
        "delta_c": dc,
        "inside_turnaround": halo.inside_turnaround,
        "concentration": halo.concentration,
        "concentration_colossus": float(r_vir / nfw.par["rs"]),
        "c200c": halo.concentration_200c,
        "mass_colossus": float(nfw.enclosedMass(r_vir)),
        "r_vir_kpc_h": float(r_vir),
        "watson_ratio_hmf": float(so.fsigma[1] / ref.fsigma[1]),
        "sigma_hmf": float(so.sigma[1]),
        "mass_hmf": float(so.m[1]),
    }
    for k, v in result.items():
        print(f"{k:>18}: {v}")
    return result


if __name__ == "__main__":
    main()
