"""Δ_c(z_c) of realistic halos against the textbook top-hat, from the Python API.

Power-law initial peaks at the no-crossing limit (eq:t_ta_max) virializing into NFW halos of
three concentrations, in the paper's ΛCDM cosmology (Ω_m, Ω_Λ) = (0.27, 0.73); Δ_c is over the
critical density at z_c (eq:delta_c_gen). Run from anywhere:

    python examples/delta_c_of_z.py [OUT.png]
"""

import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import deltac  # noqa: E402


def main(out: str) -> None:
    cosmo = deltac.Cosmology.wmap7()
    z = np.linspace(0.0, 6.0, 61)
    top_hat = deltac.top_hat_delta_c(cosmo, z)
    fig, (top, bottom) = plt.subplots(2, 1, figsize=(6.4, 6.4), sharex=True)
    top.plot(z, top_hat, "k-", label="top-hat → top-hat")
    top.plot(z, deltac.bryan_norman(cosmo, z), "k:", label="Bryan & Norman (1998)")
    for beta, style in ((0.5, "--"), (1.0, "-"), (3.0, "-.")):
        for c, colour in ((4.0, "C0"), (10.0, "C3")):
            dc = deltac.delta_c(cosmo, z, deltac.PowerLaw(beta, "max"), deltac.NFW(c))
            label = f"β = {beta:g}, NFW c = {c:g}"
            top.plot(z, dc, style, color=colour, label=label)
            bottom.plot(z, dc / top_hat, style, color=colour)
    top.set_ylabel(r"$\Delta_c$ (over $\rho_c(z_c)$)")
    top.set_yscale("log")
    top.legend(fontsize=7, ncol=2)
    bottom.set_ylabel(r"$\Delta_c / \Delta_c^{\rm top-hat}$")
    bottom.set_xlabel(r"collapse redshift $z_c$")
    fig.suptitle("Power-law peaks at the no-crossing limit into NFW halos, ΛCDM (0.27, 0.73)",
                 fontsize=9)
    fig.tight_layout()
    fig.savefig(out, dpi=120)
    print(out)


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "delta_c_of_z.png")
