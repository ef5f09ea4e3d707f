#!/usr/bin/env python3
"""Coefficients of `atan_series` in src/mvc/weights.rs.

P(z) interpolates f(z) = (atan(sqrt z) / sqrt z - 1) / z at the n + 1 Chebyshev nodes of
[0, tan(pi/16)^2], so that atan(t) = t + t z P(t^2) on |t| <= tan(pi/16). Everything is
computed in 50-digit decimal arithmetic from the alternating series of f; the script prints,
per degree, the largest relative error z |P(z) - f(z)| that the double-rounded coefficients
add to atan(t), and the coefficients (lowest power first). The kernel uses degree 7.
"""
from decimal import Decimal as D, getcontext
import math

getcontext().prec = 50
Z_MAX = D(math.tan(math.pi / 16)) ** 2


def f(z):
    """sum_{k>=1} (-1)^k z^(k-1) / (2k+1), i.e. (atan(sqrt z)/sqrt z - 1)/z."""
    total, power, k = D(0), D(1), 1
    while True:
        term = power / (2 * k + 1)
        if abs(term) < D(10) ** -45:
            return total
        total += -term if k % 2 == 1 else term
        power *= z
        k += 1


def interpolant(degree):
    """Monomial coefficients of the Chebyshev-node interpolant, by Gaussian elimination."""
    nodes = [(D(math.cos((2 * i + 1) * math.pi / (2 * degree + 2))) + 1) / 2 * Z_MAX for i in range(degree + 1)]
    a = [[z ** k for k in range(degree + 1)] for z in nodes]
    b = [f(z) for z in nodes]
    n = degree + 1
    for col in range(n):
        pivot = max(range(col, n), key=lambda r: abs(a[r][col]))
        a[col], a[pivot], b[col], b[pivot] = a[pivot], a[col], b[pivot], b[col]
        for row in range(col + 1, n):
            factor = a[row][col] / a[col][col]
            for k in range(col, n):
                a[row][k] -= factor * a[col][k]
            b[row] -= factor * b[col]
    x = [D(0)] * n
    for row in reversed(range(n)):
        x[row] = (b[row] - sum(a[row][k] * x[k] for k in range(row + 1, n))) / a[row][row]
    return [float(c) for c in x]


for degree in (6, 7, 8):
    coefficients = interpolant(degree)
    worst = D(0)
    for i in range(2001):
        z = Z_MAX * i / 2000
        p = D(0)
        for c in reversed(coefficients):
            p = p * z + D(c)
        worst = max(worst, abs(z * (p - f(z))))
    print(degree, "%.1e" % worst, ", ".join(repr(c) for c in coefficients))
