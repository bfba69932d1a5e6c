#!/usr/bin/env python3
"""Reference values of the BBKS peak-curvature statistics theta(gamma*nu, gamma) and
G(gamma, gamma*nu) (App. B of Rubin & Loeb; BBKS 1986 eqs. A15, 6.13, 4.4) by 40-digit mpmath
quadrature, independent of deltac's code.

f(x) is BBKS eq. A15, evaluated with enough guard digits (its closed form cancels near x = 0,
which extra working precision absorbs). The integrals over x >= 0 are split at the maximum of
exp[-(x-y)^2/(2(1-g^2))] f(x), geometrically below it and at every width above it, so
mpmath's tanh-sinh rule resolves the peak wherever it lies (for y < 0 it sits at
x ~ 8(1-g^2)/|y|, close to 0).

Usage: python3 scripts/peak_curvature_reference.py > data/peak_curvature_mpmath.csv
"""
import mpmath as mp

mp.mp.dps = 40


def f(x):
    """BBKS eq. A15, with guard digits against the cancellation of its closed form near 0."""
    x = mp.mpf(x)
    # f ~ 0.0756 x^8 while its terms are O(x): about 8 |log10 x| digits cancel.
    guard = 40 + (int(-9 * mp.log10(x)) if 0 < x < 1 else 0)
    with mp.extradps(guard):
        a = mp.sqrt(mp.mpf(5) / 2) * x
        v = ((x**3 - 3 * x) / 2 * (mp.erf(a) + mp.erf(a / 2))
             + mp.sqrt(2 / (5 * mp.pi)) * ((31 * x**2 / 4 + mp.mpf(8) / 5) * mp.exp(-5 * x**2 / 8)
                                           + (x**2 / 2 - mp.mpf(8) / 5) * mp.exp(-5 * x**2 / 2)))
    return +v


def stats(g, y):
    g, y = mp.mpf(g), mp.mpf(y)
    s2 = 1 - g * g
    logw = lambda x: -(x - y) ** 2 / (2 * s2) + mp.log(f(x))
    # The integrand's peak, from a log grid 1e-4 .. 1e4 refined by a local maximiser.
    xs = [mp.mpf(10) ** (k / mp.mpf(100)) for k in range(-400, 401)]
    peak = max(xs, key=logw)
    peak = mp.findroot(lambda x: mp.diff(logw, x), peak)
    # Its width: the curvature of ln(integrand) at the peak.
    width = 1 / mp.sqrt(-mp.diff(logw, peak, 2))
    # Panels: geometric towards 0 below the peak, one width each above it, out to where the
    # integrand has fallen by e^-300; then the tail to infinity.
    pts = [mp.mpf(0)] + [peak * mp.mpf(2) ** -k for k in range(16, 0, -1)]
    k = 0
    while True:
        x = peak + k * width
        if x > 0:
            pts.append(x)
        if logw(x) < logw(peak) - 300:
            break
        k += 1
    pts = sorted(set(pts)) + [mp.inf]
    # mpmath's stopping rule is absolute, so integrate the integrand scaled to 1 at its peak.
    scale = logw(peak)
    wn = lambda x: mp.exp(-(x - y) ** 2 / (2 * s2) - scale) * f(x)
    m0, e0 = mp.quad(wn, pts, error=True)
    m1, e1 = mp.quad(lambda x: (x - y) * wn(x), pts, error=True)
    assert e0 < mp.mpf(10) ** -25 * m0 and e1 < mp.mpf(10) ** -25 * abs(m1), (g, y, e0, e1)
    theta = m1 / m0
    G = mp.exp(scale) * m0 / mp.sqrt(2 * mp.pi * s2)
    return theta, G


if __name__ == "__main__":
    print("# theta(gamma*nu, gamma) = int (x-y) e^{-(x-y)^2/(2(1-g^2))} f dx / int e^{...} f dx and")
    print("# G(gamma, y) = [2 pi (1-g^2)]^{-1/2} int_0^inf e^{...} f dx (BBKS eq. A15 weight f),")
    print("# y = gamma*nu; mpmath " + mp.__version__ + " quad at 40 digits (error estimates < 1e-25 asserted),")
    print("# ln_G is given because G underflows double precision in the steepest cases;")
    print("# made by scripts/peak_curvature_reference.py (values printed to 17 significant digits)")
    print("gamma,gamma_nu,theta,G,ln_G")
    for g in ["0.3", "0.5", "0.7", "0.9", "0.95", "0.99"]:
        for y in ["-10", "-5", "-3", "-1", "-0.3", "0.5", "2", "6"]:
            t, G = stats(g, y)
            print(f"{g},{y},{mp.nstr(t, 17)},{mp.nstr(G, 17)},{mp.nstr(mp.log(G), 17)}")
