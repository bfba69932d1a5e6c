#!/usr/bin/env python3
"""Independent 30-digit ΛCDM reference values for deltac (Rubin & Loeb), by mpmath quadrature of
the paper's integrals; nothing here uses deltac's code.

For (Ω_m, Ω_Λ) = (0.27, 0.73), H0 = 1:
  * the exact seed d = δ̄_i(R_i)/a_i collapsing at z_c: 2·𝓘(0, 𝔵_TA(d), d) (eq:def_I,
    eq:collapse_time) = H0·t(a_c) (eq:friedmann), with 𝔵_TA the smallest positive root of
    eq:cubic_ta;
  * the top-hat Δ_c(z_c) (eq:cubic_gen with 𝒰 = 𝒰^Λ = 1, 𝒦 = 0, and eq:delta_c_gen);
  * the no-crossing limit (δ̄_i(0)/δ̄_i(R_i))_max at z_c (eq:t_ta_max): t_c(C·d) = t_ta(d);
  * Δ_c for power-law initial profiles (eq:initial_density_profile, slope β, central ratio C)
    virializing into NFW profiles of concentration c: R_vir/R_ta from eq:cubic_gen with
    𝒰_vir, 𝒰_vir^Λ the quadratures eq:zeta, eq:U_lam_non_dim of the NFW density, and the
    turn-around combination 𝒰_ta − 𝒦_ta + ζ𝒰_ta^Λ from shell-by-shell energy conservation,
    5𝔛_ta ∫₀¹ x⁴ [(5/3) shape(x) d − Ω_k/Ω_m] dx (the derivation is in the docs of
    `collapse::energy_identity`; deltac computes the three energies separately from its x→y
    mapping, so this is a second path for the same number).

Usage: python3 scripts/lcdm_reference.py > data/lcdm_reference.csv
"""
import mpmath as mp

mp.mp.dps = 30
OM, OL = mp.mpf("0.27"), mp.mpf("0.73")
OK = 1 - OM - OL


def e2(a):
    return OM / a**3 + OK / a**2 + OL


def age(a):
    # H0 t(a) = ∫₀^a da'/(a' E(a')) = ∫₀^a √a' da'/√(Ω_m + Ω_k a' + Ω_Λ a'³), with a' = s²
    # to remove the √a' end point behaviour.
    return mp.quad(lambda s: 2 * s**2 / mp.sqrt(OM + OK * s**2 + OL * s**6), [0, mp.sqrt(a)])


def x_ta(d):
    c = OK - mp.mpf(5) / 3 * d * OM
    roots = mp.polyroots([OL, 0, c, OM], maxsteps=200, extraprec=60)
    return min(mp.re(r) for r in roots if abs(mp.im(r)) < mp.mpf(10) ** -20 and mp.re(r) > 0)


def t_ta(d):
    """H0 t_ta = 𝓘(0, 𝔵_TA, d). With P(λ) = Ω_Λλ³ + cλ + Ω_m = (X − λ)·g(λ), g = Ω_m/X − Ω_Λλ(λ + X)
    (P(X) = 0), and λ = X sin²(ψ/2): dλ/√(P/λ) = X sin²(ψ/2)/√g dψ on [0, π], free of the
    end-point singularity."""
    x = x_ta(d)
    g = lambda lam: OM / x - OL * lam * (lam + x)
    return mp.quad(lambda psi: x * mp.sin(psi / 2) ** 2 / mp.sqrt(g(x * mp.sin(psi / 2) ** 2)),
                   [0, mp.pi / 2, mp.pi])


def seed(z_c):
    a_c = 1 / (1 + mp.mpf(z_c))
    target = age(a_c)
    # Bracket: above the critical seed eq:di_ai_cr, and 2.5(1 + z_c) (the E-dS seed is
    # 1.686(1 + z_c)·(3/5)^0 ≈ 1.69(1 + z_c); Λ only raises it).
    critical = 3 / (10 * OM) * (2 * OK + 3 * (2 * OL * OM**2) ** (mp.mpf(1) / 3))
    lo = max(critical * mp.mpf("1.0001"), mp.mpf("1.6") * (1 + mp.mpf(z_c)))
    return mp.findroot(lambda d: 2 * t_ta(d) - target, (lo, mp.mpf("2.5") * (1 + mp.mpf(z_c))),
                       solver="anderson", tol=mp.mpf(10) ** -50)


def omega_m_at(z):
    a = 1 / (1 + mp.mpf(z))
    return OM / a**3 / e2(a)


def smallest_positive_root(a3, a1, a0):
    roots = mp.polyroots([a3, 0, a1, a0], maxsteps=200, extraprec=60)
    return min(mp.re(r) for r in roots if abs(mp.im(r)) < mp.mpf(10) ** -20 and mp.re(r) > 0)


def delta_c(z_c, d, binding, u_vir, ul_vir):
    x = x_ta(d)
    zeta = OL / OM * x**3
    rho = smallest_positive_root(4 * zeta * ul_vir, -2 * binding(x, zeta), u_vir)
    a_c = 1 / (1 + mp.mpf(z_c))
    return rho ** -3 * a_c**3 * omega_m_at(z_c) / x**3


def top_hat(z_c):
    d = seed(z_c)
    return delta_c(z_c, d, lambda x, zeta: 1 + zeta, 1, 1)


def limit(z_c):
    d = seed(z_c)
    half = t_ta(d)
    return mp.findroot(lambda c: 2 * t_ta(c * d) - half, (mp.mpf("1.3"), mp.mpf("1.7")),
                       solver="anderson", tol=mp.mpf(10) ** -50)


def nfw_energies(c):
    c = mp.mpf(c)
    m = lambda y: mp.log(1 + y) - y / (1 + y)
    rho = lambda w: c**3 / (3 * m(c)) / (c * w * (1 + c * w) ** 2)
    mass = lambda w: m(c * w) / m(c)
    pts = [0, 1 / c, 1] if c > 1 else [0, 1]
    u = 5 * mp.quad(lambda w: mass(w) * rho(w) * w, pts)
    ul = 5 * mp.quad(lambda w: rho(w) * w**4, pts)
    return u, ul


def power_law_nfw(z_c, beta, central, c):
    d = seed(z_c)
    beta, central = mp.mpf(beta), mp.mpf(central)
    shape = lambda x: central - (central - 1) * x**beta
    moment = mp.quad(lambda x: x**4 * (mp.mpf(5) / 3 * shape(x) * d - OK / OM), [0, 1])
    u, ul = nfw_energies(c)
    return delta_c(z_c, d, lambda x, zeta: 5 * x * moment, u, ul)


if __name__ == "__main__":
    print("# Independent LCDM references for deltac, (Omega_m, Omega_Lambda) = (0.27, 0.73):")
    print("# mpmath " + mp.__version__ + " at 30 digits, made by scripts/lcdm_reference.py")
    print("# (the paper's integrals eq:def_I, eq:friedmann, eq:cubic_ta, eq:cubic_gen,")
    print("# eq:delta_c_gen, eq:zeta, eq:U_lam_non_dim; see the script's docstring).")
    print("# columns: quantity,z_c,beta,central_ratio,concentration,value")
    for z in ["0", "1", "10"]:
        print(f"seed,{z},,,,{mp.nstr(seed(z), 20)}")
        print(f"delta_c_top_hat,{z},,,,{mp.nstr(top_hat(z), 20)}")
    for z in ["0", "1"]:
        print(f"max_central_ratio,{z},,,,{mp.nstr(limit(z), 20)}")
    for z in ["0", "1"]:
        for beta in ["0.5", "1", "3", "6"]:
            for c in ["1", "5", "10", "30"]:
                v = power_law_nfw(z, beta, "1.4", c)
                print(f"delta_c_power_law_nfw,{z},{beta},1.4,{c},{mp.nstr(v, 20)}")
