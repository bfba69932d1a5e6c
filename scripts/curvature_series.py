#!/usr/bin/env python3
"""Taylor coefficients of the BBKS curvature weight f(x) (BBKS 1986 eq. A15; App. B of Rubin &
Loeb) about x = 0, the constant F_SERIES in crates/peaks/src/curvature.rs.

f(x) = (x³ − 3x)/2 [erf(√(5/2) x) + erf(√(5/2) x/2)]
       + √(2/(5π)) [(31x²/4 + 8/5) e^{−5x²/8} + (x²/2 − 8/5) e^{−5x²/2}]
is even and starts at x⁸ (its closed form cancels to ~3 digits at x = 0.6). mpmath's Taylor
expansion at 80 digits gives the coefficients of x⁸, x¹⁰, …, x³⁸ printed below (those of x⁰ …
x⁶ and of the odd powers vanish, which the script checks).

Usage: python3 scripts/curvature_series.py
"""
import mpmath as mp

mp.mp.dps = 80


def f(x):
    a = mp.sqrt(mp.mpf(5) / 2) * x
    return ((x**3 - 3 * x) / 2 * (mp.erf(a) + mp.erf(a / 2))
            + mp.sqrt(2 / (5 * mp.pi)) * ((31 * x**2 / 4 + mp.mpf(8) / 5) * mp.exp(-5 * x**2 / 8)
                                          + (x**2 / 2 - mp.mpf(8) / 5) * mp.exp(-5 * x**2 / 2)))


if __name__ == "__main__":
    c = mp.taylor(f, 0, 38)
    for n in range(8):
        assert abs(c[n]) < mp.mpf(10) ** -60, (n, c[n])
    for n in range(9, 39, 2):
        assert abs(c[n]) < mp.mpf(10) ** -60, (n, c[n])
    for n in range(8, 39, 2):
        print(f"x^{n}: {mp.nstr(c[n], 17)}")
