#!/usr/bin/env python3
"""Reference membrane states for tests/forward/membrane_test.cc, in 40-digit arithmetic (mpmath).

Independent of capfit's spectral discretisation: the shapes are analytic parametrisations in the
material angle theta, first and second geometric derivatives are written by hand, and the
derivatives the equilibrium equations need (dT1/dtheta, d(r m1)/dtheta, d(r Q)/dtheta) are taken
by mpmath's high-precision numerical differentiation. The poles are evaluated at theta = 1e-20
and pi - 1e-20, where the finite limits hold to O(1e-40).

Writes tests/data/membrane_reference.csv. Run: python3 scripts/reference/membrane_reference.py
(needs python3-mpmath).
"""
import csv
import os
from mpmath import mp, mpf, cos, sin, sqrt, pi, diff

mp.dps = 40

# (name, x(t), x', x'', r(t), r', r'', a0)
def spheroid(A, B, a0):
    return (lambda t: A * cos(t), lambda t: -A * sin(t), lambda t: -A * cos(t),
            lambda t: B * sin(t), lambda t: B * cos(t), lambda t: -B * sin(t), mpf(a0))

def concave_rear(s, a0):
    # x = s (cos t + 0.35 cos 2t), r = s sin t: rear pole curvature -0.4/s (a parachute).
    return (lambda t: s * (cos(t) + mpf('0.35') * cos(2 * t)),
            lambda t: s * (-sin(t) - mpf('0.7') * sin(2 * t)),
            lambda t: s * (-cos(t) - mpf('1.4') * cos(2 * t)),
            lambda t: s * sin(t), lambda t: s * cos(t), lambda t: -s * sin(t), mpf(a0))

SHAPES = {
    'prolate': spheroid(mpf('1.2'), mpf('0.85'), '0.9'),
    'oblate': spheroid(mpf('0.8'), mpf('1.05'), '0.9'),
    'concave': concave_rear(mpf('0.85'), '0.8'),
}

def T_mr(psi):
    return lambda l1, l2: (l1**2 - 1 / (l1 * l2)**2) * (psi + l2**2 * (1 - psi)) / (l1 * l2)
def T_sk(C):
    return lambda l1, l2: (l1**2 * (l1**2 - 1) + C * (l1 * l2)**2 * ((l1 * l2)**2 - 1)) / (l1 * l2)
def T_es(A):
    return lambda l1, l2: (l1**2 - l2**2) / (2 * l1**2 * l2**2) + A * (l1 * l2 - 1)

LAWS = {  # name, parameter -> (tension, bending Poisson ratio)
    ('sk', '1'): (T_sk(mpf(1)), mpf(1) / 2),
    ('mr', '0'): (T_mr(mpf(0)), mpf(1) / 2),
    ('mr', '1'): (T_mr(mpf(1)), mpf(1) / 2),
    ('es', '3'): (T_es(mpf(3)), mpf(2) / 4),
}

def state(shape, law, B, t):
    x, xt, xtt, r, rt, rtt, a0 = shape
    T, nu = law
    J = lambda t: sqrt(xt(t)**2 + rt(t)**2)
    l1 = lambda t: J(t) / a0
    l2 = lambda t: r(t) / (a0 * sin(t))
    C1 = lambda t: (rtt(t) * xt(t) - xtt(t) * rt(t)) / J(t)**3
    C2 = lambda t: -xt(t) / (J(t) * r(t))
    T1 = lambda t: T(l1(t), l2(t))
    T2 = lambda t: T(l2(t), l1(t))
    c0 = 1 / a0
    k1 = lambda t: l1(t) * C1(t) - c0
    k2 = lambda t: l2(t) * C2(t) - c0
    m1 = lambda t: B * (k1(t) + nu * k2(t)) / l2(t)
    m2 = lambda t: B * (k2(t) + nu * k1(t)) / l1(t)
    Q = lambda t: (rt(t) / J(t) * m2(t) - diff(lambda u: r(u) * m1(u), t) / J(t)) / r(t)
    lt = diff(T1, t) / J(t) + rt(t) / (J(t) * r(t)) * (T1(t) - T2(t))
    ln = -C1(t) * T1(t) - C2(t) * T2(t)
    if B != 0:
        lt -= C1(t) * Q(t)
        ln -= diff(lambda u: r(u) * Q(u), t) / (J(t) * r(t))
    return [l1(t), l2(t), C1(t), C2(t), T1(t), T2(t), m1(t), m2(t), lt, ln]

def main():
    out = os.path.join(os.path.dirname(__file__), '..', '..', 'tests', 'data', 'membrane_reference.csv')
    eps = mpf('1e-20')
    with open(out, 'w', newline='') as f:
        f.write('# capfit membrane reference states (scripts/reference/membrane_reference.py), '
                'mpmath 40 digits; theta_j = pi j/16; tensions in G_s, lengths in R\n')
        w = csv.writer(f)
        w.writerow(['shape', 'law', 'param', 'bending', 'j', 'lambda1', 'lambda2', 'C1', 'C2',
                    'T1', 'T2', 'm1', 'm2', 'load_t', 'load_n'])
        for sname, shape in SHAPES.items():
            for (lname, lparam), law in LAWS.items():
                for B in ('0', '0.01'):
                    for j in range(17):
                        t = pi * j / 16
                        if j == 0: t = eps
                        if j == 16: t = pi - eps
                        vals = state(shape, law, mpf(B), t)
                        w.writerow([sname, lname, lparam, B, j] + [mp.nstr(v, 20) for v in vals])

if __name__ == '__main__':
    main()
