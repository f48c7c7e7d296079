#!/usr/bin/env python3
"""Code generator for the crane equations of motion (model/crane_eom_gen.c).

Run from the repository root:   python3 model/gen/gen_eom.py
Needs sympy (only to regenerate; the generated C is committed).

Physics (../shared/model.md, thesis eqs 2.8-2.10, 2.19-2.27, 3.21, 5.3-5.9):
  generalized coordinates q = (x_v, y_v, theta_v, x_T, l, r_x, r_y, theta_s)
    x_v, y_v  vehicle position, m        theta_v  vehicle yaw, rad
    x_T       trolley position along the top beam (vehicle frame), m
    l         cable length, m
    r_x, r_y  Cartesian swing of the spreader (vehicle frame), m
    theta_s   spreader rotation relative to the trolley, rad
  the first five are motored (their accelerations u are inputs), the last
  three are free.
  p_T = (x_v + x_T cos th_v, y_v + x_T sin th_v, z_T)
  p_s = p_T + (1 - qh(l, th_s)/l) Rz(th_v) (r_x, r_y, -sqrt(l^2 - r_x^2 - r_y^2))
  T = 1/2 m |p_s'|^2 + 1/2 I (th_v' + th_s')^2,  U = m g z_s
  Lagrange's equations for the free coordinates f reduce, for a point mass,
  to  m (dp/df)^T (p_s'' + g e_z) + I (th_v'' + th_s'') [f == th_s] = Q_f,
  with p_s'' = J q'' + (dJ/dt) q'. Solved as M(x) qf'' = b(x, u).
  Damping: the swing-rate vector splits into radial and tangential parts,
    Q_(r_x,r_y) = -m (D_alpha I2 + (D_r - D_alpha) P) (r_x', r_y'),
    P = (r r^T + eps^2 I2) / (r.r + eps^2)   (eps regularises the undefined
    split at r = 0; P = I2 - r_perp r_perp^T / (r.r + eps^2), so the tangential
    part r_perp . r' / |r| is what is regularised: a planar swing, r' parallel
    to r, has r_perp . r' = 0 and sees D_r exactly, also through r = 0),
    Q_th_s = -I D_theta th_s'.
  Hoist models: none (qh = 0, theta_s frozen), quadratic (thesis eq 3.21),
  exact (r = 0 closed form).

Emits, for each hoist model H in {none, quad, exact}:
  crane_gen_H_mb(par, x, u, M[6], b[3])           M packed upper (00,01,02,11,12,22)
  crane_gen_H_mb_jac(par, x, u, M, b, dM[6*16], db[3*16], dbu[3*5])
  crane_gen_H_kin(par, x, ps[3], vs[3], E[1])     spreader position, velocity, energy
  crane_gen_H_kin_jac(par, x, dps[3*16], dvs[3*16])
"""
import sympy as sp
import sys

x = sp.symbols('x0:16', real=True)
u = sp.symbols('u0:5', real=True)
q = x[:8]
qd = x[8:]
# parameters: struct fields
m, I, g, zT, R, Dr, Da, Dth, eps = sp.symbols('P_m P_I P_g P_zT P_R P_Dr P_Da P_Dth P_eps', positive=True)
par_names = {m: 'par->m_s', I: 'par->I_s', g: 'par->g', zT: 'par->z_T', R: 'par->R',
             Dr: 'par->D_r', Da: 'par->D_alpha', Dth: 'par->D_theta', eps: 'par->eps'}

xv, yv, thv, xT, l, rx, ry, ths = q


def hoist(model):
    if model == 'none':
        return sp.Integer(0)
    if model == 'quad':
        return (l - sp.sqrt(l**2 - 2 * R**2)) * (2 * ths / sp.pi)**2
    if model == 'exact':
        return l - sp.sqrt(l**2 - 4 * R**2 * sp.sin(ths / 2)**2)
    raise ValueError(model)


def build(model):
    qh = hoist(model)
    c, s = sp.cos(thv), sp.sin(thv)
    w = sp.sqrt(l**2 - rx**2 - ry**2)
    k = 1 - qh / l
    cab = sp.Matrix([c * rx - s * ry, s * rx + c * ry, -w])
    ps = sp.Matrix([xv + xT * c, yv + xT * s, zT]) + k * cab
    J = ps.jacobian(sp.Matrix(q))          # 3 x 8
    qdv = sp.Matrix(qd)
    vs = J * qdv
    cterm = vs.jacobian(sp.Matrix(q)) * qdv  # (dJ/dt) q'
    free = [5, 6, 7]
    Jm = J[:, :5]
    um = sp.Matrix(u)
    acc_known = Jm * um + cterm + sp.Matrix([0, 0, g])
    Jf = J[:, 5:8]
    M = m * Jf.T * Jf
    M[2, 2] += I
    # damping
    rr = rx**2 + ry**2 + eps**2
    P = sp.Matrix([[rx * rx + eps**2, rx * ry], [rx * ry, ry * ry + eps**2]]) / rr
    rdot = sp.Matrix([qd[5], qd[6]])
    Qs = -m * (Da * rdot + (Dr - Da) * P * rdot)
    Q = sp.Matrix([Qs[0], Qs[1], -I * Dth * qd[7]])
    b = Q - m * Jf.T * acc_known
    b[2] -= I * u[2]
    if model == 'none':
        # theta_s frozen: its row becomes theta_s'' = 0, decoupled
        M[0, 2] = M[2, 0] = M[1, 2] = M[2, 1] = 0
        M[2, 2] = 1
        b[2] = 0
    E = sp.Rational(1, 2) * m * (vs.T * vs)[0] + m * g * ps[2]
    if model != 'none':
        E += sp.Rational(1, 2) * I * (qd[2] + qd[7])**2
    return M, b, ps, vs, E


def emit(name, args, outs, body_exprs):
    """outs: list of (cname, [exprs])"""
    flat = []
    for _, ex in outs:
        flat.extend(ex)
    repl, red = sp.cse(flat, symbols=sp.numbered_symbols('t'), optimizations='basic')
    lines = ['void %s(%s)' % (name, args), '{']
    sub = {}
    for sym in list(par_names):
        sub[sym] = sp.Symbol(par_names[sym])
    for i in range(16):
        sub[x[i]] = sp.Symbol('x[%d]' % i)
    for i in range(5):
        sub[u[i]] = sp.Symbol('u[%d]' % i)
    for t, e in repl:
        lines.append('    const double %s = %s;' % (t, sp.ccode(e.xreplace(sub))))
    k = 0
    for cname, ex in outs:
        for i in range(len(ex)):
            lines.append('    %s[%d] = %s;' % (cname, i, sp.ccode(red[k].xreplace(sub))))
            k += 1
    uses_u = any(('u[' in ln) for ln in lines)
    uses_x = any(('x[' in ln) for ln in lines)
    if not uses_u and 'const double *u' in args:
        lines.insert(2, '    (void)u;')
    if not uses_x and 'const double *x' in args:
        lines.insert(2, '    (void)x;')
    if not any(('par->' in ln) for ln in lines):
        lines.insert(2, '    (void)par;')
    lines.append('}')
    return '\n'.join(lines) + '\n'


def gen(model):
    M, b, ps, vs, E = build(model)
    Mp = [M[0, 0], M[0, 1], M[0, 2], M[1, 1], M[1, 2], M[2, 2]]
    bl = [b[i] for i in range(3)]
    out = []
    A = 'const crane_gen_par *par, const double *x, const double *u'
    out.append(emit('crane_gen_%s_mb' % model, A + ', double *M, double *b',
                    [('M', Mp), ('b', bl)], None))
    dM = [sp.diff(e, x[j]) for e in Mp for j in range(16)]
    db = [sp.diff(e, x[j]) for e in bl for j in range(16)]
    dbu = [sp.diff(e, u[j]) for e in bl for j in range(5)]
    out.append(emit('crane_gen_%s_mb_jac' % model,
                    A + ', double *M, double *b, double *dM, double *db, double *dbu',
                    [('M', Mp), ('b', bl), ('dM', dM), ('db', db), ('dbu', dbu)], None))
    K = 'const crane_gen_par *par, const double *x'
    out.append(emit('crane_gen_%s_kin' % model, K + ', double *ps, double *vs, double *E',
                    [('ps', list(ps)), ('vs', list(vs)), ('E', [E])], None))
    dps = [sp.diff(e, x[j]) for e in ps for j in range(16)]
    dvs = [sp.diff(e, x[j]) for e in vs for j in range(16)]
    out.append(emit('crane_gen_%s_kin_jac' % model, K + ', double *dps, double *dvs',
                    [('dps', dps), ('dvs', dvs)], None))
    return out


def main():
    path = sys.argv[1] if len(sys.argv) > 1 else 'model/crane_eom_gen.c'
    parts = ['/* Generated by model/gen/gen_eom.py from the crane Lagrangian: do not edit.\n'
             ' * See that script for the equations, frames and units. */\n'
             '#include <math.h>\n#include "crane_eom_gen.h"\n#ifndef M_PI\n#define M_PI 3.14159265358979323846\n#endif\n\n']
    for model in ('none', 'quad', 'exact'):
        sys.stderr.write('generating %s\n' % model)
        parts.extend(gen(model))
    with open(path, 'w') as f:
        f.write('\n'.join(parts))


if __name__ == '__main__':
    main()
