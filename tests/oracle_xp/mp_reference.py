#!/usr/bin/env python3
"""mp_reference.py - 40-digit reference mass matrices for system_xp_oracle's self-check.

Writes xp_mp_cases.h (to the path given, default: next to this script): a few adversarial
two-link cases (the issue 15 geometry: the second joint on the first one's axis after a fixed
rotation of 3e-12 about a perpendicular axis; the same antiparallel; CAD angles near 90-degree
turns; joint angles of 1e9 rad) as exact double inputs (hex literals) and their mass matrices
in 40 digits. The matrix is formed here from the kinetic energy (polarisation of
T(V) = sum 1/2 m |v_c|^2 + 1/2 w . I w over outward-propagated body velocities), not from the
Jacobian sum the long double reference uses. Needs python3-mpmath (Debian). Test tooling only;
not run by ctest. Deterministic: the inputs come from a fixed seed.
"""
import os
import random
import struct
import sys

import mpmath as mp

mp.mp.dps = 40


def hexd(x):
    return float(x).hex()


def unit(v):
    n = sum(c * c for c in v) ** 0.5
    return [c / n for c in v]


def quat_axis_angle(a, ang):
    import math
    a = unit(a)
    s = math.sin(ang / 2)
    return [math.cos(ang / 2), a[0] * s, a[1] * s, a[2] * s]


def qmul(a, b):
    return [a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3],
            a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2],
            a[0] * b[2] - a[1] * b[3] + a[2] * b[0] + a[3] * b[1],
            a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0]]


def perp(rng, a):
    t = unit([rng.uniform(-1, 1) for _ in range(3)])
    d = sum(x * y for x, y in zip(t, a))
    return unit([x - d * y for x, y in zip(t, a)])


def rand_inertia(rng, m):
    p = [m * rng.uniform(0.2, 1.0) for _ in range(3)]
    p[2] = min(p[2], p[0] + p[1]) * 0.999
    q = unit([rng.uniform(-1, 1) for _ in range(4)])
    R = mat_of_quat([mp.mpf(x) for x in q])
    I = [[float(sum(R[i][k] * p[k] * R[j][k] for k in range(3))) for j in range(3)]
         for i in range(3)]
    for i in range(3):
        for j in range(i + 1, 3):
            I[j][i] = I[i][j]
    return I


def mat_of_quat(q):
    n = mp.sqrt(sum(x * x for x in q))
    w, x, y, z = [c / n for c in q]
    return [[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]]


def rot(a, th):
    n = mp.sqrt(sum(x * x for x in a))
    a = [x / n for x in a]
    c, s = mp.cos(th), mp.sin(th)
    v = 1 - c
    return [[c + v * a[0] * a[0], v * a[0] * a[1] - s * a[2], v * a[0] * a[2] + s * a[1]],
            [v * a[1] * a[0] + s * a[2], c + v * a[1] * a[1], v * a[1] * a[2] - s * a[0]],
            [v * a[2] * a[0] - s * a[1], v * a[2] * a[1] + s * a[0], c + v * a[2] * a[2]]]


def mm(A, B):
    return [[sum(A[i][k] * B[k][j] for k in range(3)) for j in range(3)] for i in range(3)]


def mv(A, x):
    return [sum(A[i][k] * x[k] for k in range(3)) for i in range(3)]


def cross(a, b):
    return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]


def energy(case, V):
    """kinetic energy of the chain at case['theta'] for generalised velocity V"""
    M = lambda x: mp.mpf(x)
    bodies = [case['base']] + [l['body'] for l in case['links']]
    C = [[[M(1), M(0), M(0)], [M(0), M(1), M(0)], [M(0), M(0), M(1)]]]
    p = [[M(0)] * 3]
    w = [[V[3], V[4], V[5]]]
    vo = [[V[0], V[1], V[2]]]
    for k, l in enumerate(case['links'], start=1):
        A = mm(mat_of_quat([M(x) for x in l['q']]), rot([M(x) for x in l['axis']],
                                                         M(case['theta'][k - 1])))
        Ck = mm(C[k - 1], A)
        d = mv(C[k - 1], [M(x) for x in l['b']])
        p.append([p[k - 1][i] + d[i] for i in range(3)])
        wd = cross(w[k - 1], d)
        vo.append([vo[k - 1][i] + wd[i] for i in range(3)])
        n = mp.sqrt(sum(M(x) ** 2 for x in l['axis']))
        ax = mv(Ck, [M(x) / n for x in l['axis']])
        w.append([w[k - 1][i] + V[5 + k] * ax[i] for i in range(3)])
        C.append(Ck)
    T = M(0)
    for k, b in enumerate(bodies):
        r = mv(C[k], [M(x) for x in b['com']])
        vc = [vo[k][i] + cross(w[k], r)[i] for i in range(3)]
        Ib = [[M(x) for x in row] for row in b['I']]
        Iw = mv(mm(mm(C[k], Ib), [[C[k][j][i] for j in range(3)] for i in range(3)]), w[k])
        T += M(b['mass']) * sum(x * x for x in vc) / 2 + sum(x * y for x, y in zip(w[k], Iw)) / 2
    return T


def mass_matrix(case):
    dof = 6 + len(case['links'])
    e = lambda i: [mp.mpf(1) if j == i else mp.mpf(0) for j in range(dof)]
    Ti = [energy(case, e(i)) for i in range(dof)]
    M = [[None] * dof for _ in range(dof)]
    for i in range(dof):
        M[i][i] = 2 * Ti[i]
        for j in range(i + 1, dof):
            v = [a + b for a, b in zip(e(i), e(j))]
            M[i][j] = M[j][i] = energy(case, v) - Ti[i] - Ti[j]
    return M


def body(rng, lo, hi):
    m = rng.uniform(lo, hi)
    return {'mass': m, 'com': [rng.uniform(-0.8, 0.8) for _ in range(3)],
            'I': rand_inertia(rng, m)}


def make(rng, name, second_q, second_axis_sign, theta, first_axis=None):
    a = unit([rng.uniform(-1, 1) for _ in range(3)]) if first_axis is None else first_axis
    l1 = {'body': body(rng, 1, 30), 'b': [rng.uniform(-1.5, 1.5) for _ in range(3)],
          'q': unit([rng.uniform(-1, 1) for _ in range(4)]), 'axis': a}
    l2 = {'body': body(rng, 1, 30), 'b': [rng.uniform(-1.5, 1.5) for _ in range(3)],
          'q': second_q(rng, a), 'axis': [second_axis_sign * x for x in a]}
    return {'name': name, 'base': body(rng, 50, 500), 'links': [l1, l2], 'theta': theta}


def main():
    out = sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__),
                                                             'xp_mp_cases.h')
    rng = random.Random(15)
    near = lambda ang: (lambda r, a: quat_axis_angle(perp(r, a), ang))
    cad = lambda r, a: qmul(quat_axis_angle([0, 0, 1], 1.5707963),
                            quat_axis_angle([1, 0, 0], 3.1415926535))
    cases = [
        make(rng, "parallel, eps 3e-12", near(3e-12), 1, [0.7, -1.3]),
        make(rng, "antiparallel, eps 1e-10", near(1e-10), -1, [2.1, 0.4]),
        make(rng, "perpendicular, eps 1e-9", near(1.5707963267948966 + 1e-9), 1, [-0.3, 1.1]),
        make(rng, "CAD angles 1.5707963, 3.1415926535", cad, 1, [0.25, -2.5]),
        make(rng, "theta 1e9 + 0.375, -7.5e8", near(0.6), 1, [1e9 + 0.375, -7.5e8]),
    ]
    with open(out, 'w') as f:
        f.write('/* xp_mp_cases.h - generated by mp_reference.py (mpmath, 40 digits): inputs as '
                'exact doubles,\n * the mass matrix from the kinetic energy. Do not edit. */\n')
        f.write('#ifndef XP_MP_CASES_H\n#define XP_MP_CASES_H\n\n')
        f.write('typedef struct xp_mp_body {\n    double mass, com[3], I[3][3];\n} xp_mp_body;\n')
        f.write('typedef struct xp_mp_case {\n    const char *name;\n    xp_mp_body base, body[2];\n'
                '    double b[2][3], q[2][4], axis[2][3], theta[2];\n    const char *M[64];\n'
                '} xp_mp_case;\n\n')
        f.write('static const xp_mp_case xp_mp_cases[] = {\n')

        def wbody(b):
            return ('{%s, {%s}, {%s}}' % (hexd(b['mass']), ', '.join(hexd(x) for x in b['com']),
                                          ', '.join('{' + ', '.join(hexd(x) for x in r) + '}'
                                                    for r in b['I'])))

        for c in cases:
            M = mass_matrix(c)
            L = c['links']
            f.write('    {"%s",\n     %s,\n     {%s,\n      %s},\n' % (
                c['name'], wbody(c['base']), wbody(L[0]['body']), wbody(L[1]['body'])))
            for key in ('b', 'q', 'axis'):
                f.write('     {%s},\n' % ', '.join('{' + ', '.join(hexd(x) for x in l[key]) + '}'
                                                  for l in L))
            f.write('     {%s},\n     {\n' % ', '.join(hexd(x) for x in c['theta']))
            for i in range(8):
                f.write('      ' + ' '.join('"%s",' % mp.nstr(M[i][j], 36, min_fixed=0,
                                                                max_fixed=0)
                                           for j in range(8)) + '\n')
            f.write('     }},\n')
        f.write('};\n\n#endif /* XP_MP_CASES_H */\n')


if __name__ == '__main__':
    main()
