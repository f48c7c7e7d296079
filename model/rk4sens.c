/* rk4sens.c: classical fixed-step RK4 over one segment with exact discrete
 * forward sensitivities (crane_rk4_propagate; the planner's NLP integrator,
 * issue 13).
 *
 * The map x1 = Phi(x0, u, tau) is n steps of RK4 with h = tau / n and
 * constant u; its derivatives are those of the discrete map itself, not of
 * the ODE (the "internal numerical differentiation" of acados and ACADO),
 * so the NLP's Jacobian is exact to rounding for the function the NLP sees.
 * Per step, for every sensitivity column j with dh_j = dh/dp_j (1/n for the
 * duration, 0 otherwise) and du_j the input direction (unit for an input
 * column, 0 otherwise), with J_i, Ju_i the exact Jacobians of crane_rhs_jac
 * at stage i:
 *   k1 = f(x),              dk1 = J1 S + Ju1 du
 *   y2 = x + h/2 k1,        dy2 = S + h/2 dk1 + dh/2 k1,   dk2 = J2 dy2 + Ju2 du
 *   y3 = x + h/2 k2,        dy3 = S + h/2 dk2 + dh/2 k2,   dk3 = J3 dy3 + Ju3 du
 *   y4 = x + h k3,          dy4 = S + h dk3 + dh k3,       dk4 = J4 dy4 + Ju4 du
 *   x+ = x + h/6 K,         S+  = S + h/6 dK + dh/6 K,     K = k1 + 2 k2 + 2 k3 + k4.
 * Only the active states (positions and rates of the active coordinates)
 * move; the others keep their values in x0 (as crane_sim_set_active). The
 * motored coordinates are double integrators, which RK4 integrates exactly.
 */
#include <string.h>

#include "crane.h"

#define MAXA CRANE_NX
#define MAXS (CRANE_NX + 2 * CRANE_NU + 1)

/* dk[a][j] = sum_b J[A[a]][A[b]] dy[b][j] + Ju[A[a]][ucol[j]] (ucol < 0: none) */
static void stage_sens(int na, const int *A, int ns, const int *ucol, const double *J, const double *Ju,
                       const double dy[MAXA][MAXS], double dk[MAXA][MAXS])
{
    for (int a = 0; a < na; a++) {
        const double *Ja = J + A[a] * CRANE_NX;
        double *out = dk[a];
        for (int j = 0; j < ns; j++)
            out[j] = ucol[j] >= 0 ? Ju[A[a] * CRANE_NU + ucol[j]] : 0.0;
        for (int b = 0; b < na; b++) {
            double jab = Ja[A[b]];
            if (jab == 0.0)
                continue;
            const double *in = dy[b];
            for (int j = 0; j < ns; j++)
                out[j] += jab * in[j];
        }
    }
}

/* the propagation; like_sens: no sensitivities, but every stage's f from
 * the functions the sensitivity sweep calls (crane_rk4_states) */
static crane_result rk4_run(const crane_params *p, int na, const int *A, const double x0[CRANE_NX],
                            const double u[CRANE_NU], double tau, int nsteps, int nsamp, double *xs,
                            const crane_sens_req *sens, double *S, int like_sens)
{
    if (na < 1 || na > MAXA || !(tau > 0.0) || nsteps < 1)
        return CRANE_ERR_INPUT;
    if (nsamp < 1)
        nsamp = 1;
    if (nsteps % nsamp)
        nsteps += nsamp - nsteps % nsamp;
    int ns = sens ? crane_sens_count(sens) : 0;
    if (ns > MAXS || (sens && sens->nub > 0))
        return CRANE_ERR_INPUT;
    int want = sens && S && ns > 0;
    int red[CRANE_NX];
    for (int i = 0; i < CRANE_NX; i++)
        red[i] = -1;
    /* every active state in the plane (x_v, x_T, l, r_x and rates): the
     * in-plane Jacobian block suffices (crane_rhs_jac_plane, where the state
     * is planar) */
    int in_plane = 1;
    for (int a = 0; a < na; a++) {
        red[A[a]] = a;
        int q = A[a] % CRANE_NQ;
        if (q != CRANE_X_V && q != CRANE_X_T && q != CRANE_L && q != CRANE_R_X)
            in_plane = 0;
    }
    /* column setup */
    int ucol[MAXS];
    double dhc[MAXS];
    double Sx[MAXA][MAXS], dy[MAXA][MAXS], dK[MAXA][MAXS], dk[MAXA][MAXS];
    memset(Sx, 0, sizeof Sx);
    double h = tau / nsteps;
    if (want) {
        int j = 0;
        for (int k = 0; k < sens->nx0; k++, j++) {
            int r = red[sens->x0_idx[k]];
            if (r < 0)
                return CRANE_ERR_INPUT;
            Sx[r][j] = 1.0;
            ucol[j] = -1;
            dhc[j] = 0.0;
        }
        for (int k = 0; k < sens->nua; k++, j++) {
            ucol[j] = sens->ua_idx[k];
            dhc[j] = 0.0;
        }
        if (sens->want_tau) {
            ucol[j] = -1;
            dhc[j] = 1.0 / nsteps;
            j++;
        }
    } else {
        ns = 0;
    }
    double x[CRANE_NX], y[CRANE_NX], k[4][CRANE_NX], J[CRANE_NX * CRANE_NX], Ju[CRANE_NX * CRANE_NU];
    memcpy(x, x0, sizeof x);
    static const double cst[4] = {0.0, 0.5, 0.5, 1.0}; /* stage offsets */
    static const double wgt[4] = {1.0, 2.0, 2.0, 1.0};
    int per = nsteps / nsamp;
    for (int st = 0; st < nsteps; st++) {
        double K[CRANE_NX] = {0};
        if (ns)
            memset(dK, 0, sizeof dK);
        for (int s = 0; s < 4; s++) {
            /* stage point y = x + c h k_{s-1}, dy = S + c h dk_{s-1} + c dh k_{s-1} */
            memcpy(y, x, sizeof y);
            if (s > 0)
                for (int a = 0; a < na; a++)
                    y[A[a]] += cst[s] * h * k[s - 1][A[a]];
            if (ns) {
                for (int a = 0; a < na; a++)
                    for (int j = 0; j < ns; j++)
                        dy[a][j] = Sx[a][j] + (s > 0 ? cst[s] * (h * dk[a][j] + dhc[j] * k[s - 1][A[a]]) : 0.0);
                int jr = in_plane ? crane_rhs_jac_plane(p, y, u, k[s], J, Ju) : -1;
                if (jr < 0)
                    jr = crane_rhs_jac(p, y, u, k[s], J, Ju);
                if (jr)
                    return CRANE_ERR_SOLVER;
                stage_sens(na, A, ns, ucol, J, Ju, dy, dk);
                for (int a = 0; a < na; a++)
                    for (int j = 0; j < ns; j++)
                        dK[a][j] += wgt[s] * dk[a][j];
            } else if (like_sens) {
                int jr = in_plane ? crane_rhs_jac_plane(p, y, u, k[s], NULL, NULL) : -1;
                if (jr < 0)
                    jr = crane_rhs_jac(p, y, u, k[s], J, Ju);
                if (jr)
                    return CRANE_ERR_SOLVER;
            } else if (crane_rhs(p, y, u, k[s])) {
                return CRANE_ERR_SOLVER;
            }
            for (int a = 0; a < na; a++)
                K[A[a]] += wgt[s] * k[s][A[a]];
        }
        for (int a = 0; a < na; a++) {
            x[A[a]] += h / 6.0 * K[A[a]];
            for (int j = 0; j < ns; j++)
                Sx[a][j] += h / 6.0 * dK[a][j] + dhc[j] / 6.0 * K[A[a]];
        }
        if ((st + 1) % per == 0) {
            int smp = (st + 1) / per - 1;
            memcpy(xs + (size_t)smp * CRANE_NX, x, sizeof x);
            if (ns) {
                double *Sj = S + (size_t)smp * CRANE_NX * ns;
                memset(Sj, 0, sizeof(double) * CRANE_NX * (size_t)ns);
                for (int a = 0; a < na; a++)
                    for (int j = 0; j < ns; j++)
                        Sj[j * CRANE_NX + A[a]] = Sx[a][j];
            }
        }
    }
    return CRANE_OK;
}

crane_result crane_rk4_propagate(const crane_params *p, int na, const int *A, const double x0[CRANE_NX],
                                 const double u[CRANE_NU], double tau, int nsteps, int nsamp, double *xs,
                                 const crane_sens_req *sens, double *S)
{
    return rk4_run(p, na, A, x0, u, tau, nsteps, nsamp, xs, sens, S, 0);
}

crane_result crane_rk4_states(const crane_params *p, int na, const int *A, const double x0[CRANE_NX],
                              const double u[CRANE_NU], double tau, int nsteps, int nsamp, double *xs)
{
    return rk4_run(p, na, A, x0, u, tau, nsteps, nsamp, xs, NULL, NULL, 1);
}

/* Adjoint (reverse) of crane_rk4_propagate's map for a weighted sum of its
 * samples, L = sum_j w_j . x_j (crane.h). The same steps forward, each
 * stage's f, reduced Jacobians and the step's start kept on a tape; then
 * backwards through every step (mu = dL/dx after the step, kap_s = dL/dk_s):
 *   x+ = x + h/6 K:       xbar = mu, kap_s = h/6 wgt_s mu, hbar += mu . K / 6
 *   k_s = f(y_s, u):      ybar = J_s^T kap_s, ubar += Ju_s^T kap_s
 *   y_s = x + c_s h k_{s-1}: xbar += ybar, kap_{s-1} += c_s h ybar, hbar += c_s ybar . k_{s-1}
 * and dL/dtau = hbar / nsteps (h = tau / nsteps). */
static int adj_steps(int nsteps, int nsamp)
{
    if (nsamp < 1)
        nsamp = 1;
    if (nsteps % nsamp)
        nsteps += nsamp - nsteps % nsamp;
    return nsteps;
}

size_t crane_rk4_adjoint_work(int na, int nua, int nsteps, int nsamp)
{
    size_t per = (size_t)na + 4 * ((size_t)na + (size_t)na * na + (size_t)na * nua);
    return (size_t)adj_steps(nsteps, nsamp) * per + (size_t)(nsamp < 1 ? 1 : nsamp) * CRANE_NX;
}

crane_result crane_rk4_adjoint(const crane_params *p, int na, const int *A, const double x0[CRANE_NX],
                               const double u[CRANE_NU], double tau, int nsteps, int nsamp, double *xs,
                               crane_rk4_weights_fn wfn, void *user, int nua, const int *uidx, double *gx0,
                               double *gu, double *gtau, double *work)
{
    if (na < 1 || na > MAXA || nua < 0 || nua > CRANE_NU || !(tau > 0.0) || nsteps < 1 || !wfn || !work)
        return CRANE_ERR_INPUT;
    if (nsamp < 1)
        nsamp = 1;
    nsteps = adj_steps(nsteps, nsamp);
    int in_plane = 1;
    for (int a = 0; a < na; a++) {
        int q = A[a] % CRANE_NQ;
        if (q != CRANE_X_V && q != CRANE_X_T && q != CRANE_L && q != CRANE_R_X)
            in_plane = 0;
    }
    const size_t sk = (size_t)na + (size_t)na * na + (size_t)na * nua, per = (size_t)na + 4 * sk;
    double *W = work + (size_t)nsteps * per;
    static const double cst[4] = {0.0, 0.5, 0.5, 1.0};
    static const double wgt[4] = {1.0, 2.0, 2.0, 1.0};
    double x[CRANE_NX], y[CRANE_NX], k[4][CRANE_NX], J[CRANE_NX * CRANE_NX], Ju[CRANE_NX * CRANE_NU];
    memcpy(x, x0, sizeof x);
    const double h = tau / nsteps;
    const int spp = nsteps / nsamp;
    for (int st = 0; st < nsteps; st++) {
        double *tp = work + (size_t)st * per;
        double K[CRANE_NX] = {0};
        for (int a = 0; a < na; a++)
            tp[a] = x[A[a]];
        for (int s = 0; s < 4; s++) {
            memcpy(y, x, sizeof y);
            if (s > 0)
                for (int a = 0; a < na; a++)
                    y[A[a]] += cst[s] * h * k[s - 1][A[a]];
            int jr = in_plane ? crane_rhs_jac_plane(p, y, u, k[s], J, Ju) : -1;
            if (jr < 0)
                jr = crane_rhs_jac(p, y, u, k[s], J, Ju);
            if (jr)
                return CRANE_ERR_SOLVER;
            double *ks = tp + na + (size_t)s * sk, *Js = ks + na, *Jus = Js + (size_t)na * na;
            for (int a = 0; a < na; a++) {
                ks[a] = k[s][A[a]];
                for (int b = 0; b < na; b++)
                    Js[a * na + b] = J[A[a] * CRANE_NX + A[b]];
                for (int c = 0; c < nua; c++)
                    Jus[a * nua + c] = Ju[A[a] * CRANE_NU + uidx[c]];
                K[A[a]] += wgt[s] * k[s][A[a]];
            }
        }
        for (int a = 0; a < na; a++)
            x[A[a]] += h / 6.0 * K[A[a]];
        if ((st + 1) % spp == 0)
            memcpy(xs + (size_t)((st + 1) / spp - 1) * CRANE_NX, x, sizeof x);
    }
    for (int j = 0; j < nsamp; j++) {
        memset(W + (size_t)j * CRANE_NX, 0, sizeof(double) * CRANE_NX);
        wfn(user, j, xs + (size_t)j * CRANE_NX, W + (size_t)j * CRANE_NX);
    }
    double mu[MAXA] = {0}, hbar = 0.0;
    for (int c = 0; c < nua; c++)
        gu[c] = 0.0;
    for (int st = nsteps - 1; st >= 0; st--) {
        const double *tp = work + (size_t)st * per;
        if ((st + 1) % spp == 0) {
            const double *Wj = W + (size_t)((st + 1) / spp - 1) * CRANE_NX;
            for (int a = 0; a < na; a++)
                mu[a] += Wj[A[a]];
        }
        double xbar[MAXA], kap[4][MAXA];
        for (int a = 0; a < na; a++) {
            double Ka = 0.0;
            for (int s = 0; s < 4; s++) {
                Ka += wgt[s] * tp[na + (size_t)s * sk + a];
                kap[s][a] = h / 6.0 * wgt[s] * mu[a];
            }
            hbar += mu[a] * Ka / 6.0;
            xbar[a] = mu[a];
        }
        for (int s = 3; s >= 0; s--) {
            const double *ks = tp + na + (size_t)s * sk, *Js = ks + na, *Jus = Js + (size_t)na * na;
            (void)ks;
            double ybar[MAXA] = {0};
            for (int b = 0; b < na; b++) {
                double kb = kap[s][b];
                if (kb == 0.0)
                    continue;
                for (int a = 0; a < na; a++)
                    ybar[a] += Js[b * na + a] * kb;
                for (int c = 0; c < nua; c++)
                    gu[c] += Jus[b * nua + c] * kb;
            }
            for (int a = 0; a < na; a++)
                xbar[a] += ybar[a];
            if (s > 0) {
                const double *kp = tp + na + (size_t)(s - 1) * sk;
                for (int a = 0; a < na; a++) {
                    kap[s - 1][a] += cst[s] * h * ybar[a];
                    hbar += cst[s] * ybar[a] * kp[a];
                }
            }
        }
        memcpy(mu, xbar, sizeof(double) * (size_t)na);
    }
    for (int a = 0; a < na; a++)
        gx0[a] = mu[a];
    *gtau = hbar / nsteps;
    return CRANE_OK;
}
