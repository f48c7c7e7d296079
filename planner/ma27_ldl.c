/* ma27_ldl.c: MA27's entry points on SuiteSparse's LDL (issue 13:
 * [plan] stack_linear_solver = ldl for planar moves over stacks, off by
 * default; [plan] plain_linear_solver = ldl for planar moves without, set
 * in cases/yard/yard.ini).
 *
 * Debian's Ipopt 3.11.9 is built with the HSL loader: linear_solver =
 * ma27 makes its Ma27TSolverInterface call ma27id_/ma27ad_/ma27bd_/ma27cd_,
 * which libipopt defines as stubs that dlopen libhsl.so. The calls go
 * through libipopt's PLT, so the definitions here (in the executable)
 * interpose them, as mumps_save.c does for MUMPS; LSL_isMA27available is
 * interposed so that Ipopt does not look for libhsl.so at all.
 *
 * The factorisation: Ipopt's augmented system K = [W + Sx, J^T; J, -Dc]
 * (x and slacks first; with limited_memory_aug_solver = extended, max_rank
 * extra rows for the low-rank update, dense over x). Its rows are split
 * into a tail (the dense rows: more than TAIL_DEG entries, at most
 * TAIL_MAX of them) and the sparse rest K11. K11 is ordered by CAMD with
 * the rows of positive diagonal (x and slacks: B0 + Sigma > 0) before the
 * others (constraints, diagonal -delta_c <= 0), so that LDL^T without
 * pivoting eliminates the primal variables first (their pivots > 0) and
 * then the constraints on the Schur complement -(delta_c + J S^-1 J^T),
 * negative definite when J has full rank. The tail's Schur complement S =
 * K22 - K21 K11^-1 K12 (small, dense) is factorised by LAPACK's dsytrf
 * (Bunch-Kaufman). The inertia: the signs of D and of S's block diagonal
 * (INFO(15)). A zero pivot (below PIV_REL of the magnitudes of the terms
 * it is the difference of: cancellation's noise) is reported as MA27's
 * IFLAG = 3 (singular), which makes Ipopt regularise (delta_c > 0).
 *
 * Everything lives in the arrays Ipopt keeps for MA27: the pivot order in
 * IKEEP (computed at the first factorisation of a structure, again only
 * when a diagonal's sign class changes), the factors in IW and A; too
 * small arrays are reported as MA27 does (IFLAG = -3 / -4 with the size
 * needed). Nothing is global: the functions are reentrant (the planner's
 * Ipopt lock still serialises them). Out of memory: IFLAG = -1, which
 * Ipopt reports as a fatal error of the linear solver. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <camd.h>
#include <ldl.h>

#include "plan_ipopt.h"
#include "rtg_util.h"

#define TAIL_DEG 60
#define TAIL_MAX 64
#define MAGIC 0x4c444c31
#define PIV_REL 1e-13

void dsytrf_(const char *uplo, const int *n, double *a, const int *lda, int *ipiv, double *work, const int *lwork,
             int *info);
void dsytrs_(const char *uplo, const int *n, const int *nrhs, const double *a, const int *lda, const int *ipiv,
             double *b, const int *ldb, int *info);

int plan_ldl_linked(void) { return 1; }

int LSL_isMA27available(void);
int LSL_isMA27available(void) { return 1; }

void ma27id_(int *icntl, double *cntl);
void ma27id_(int *icntl, double *cntl)
{
    memset(icntl, 0, 30 * sizeof *icntl);
    memset(cntl, 0, 5 * sizeof *cntl);
    cntl[0] = 1e-8;
}

void ma27ad_(int *n, int *nz, const int *irn, const int *icn, int *iw, int *liw, int *ikeep, int *iw1, int *nsteps,
             int *iflag, int *icntl, double *cntl, int *info, double *ops);
void ma27ad_(int *n, int *nz, const int *irn, const int *icn, int *iw, int *liw, int *ikeep, int *iw1, int *nsteps,
             int *iflag, int *icntl, double *cntl, int *info, double *ops)
{
    (void)irn, (void)icn, (void)iw, (void)liw, (void)iw1, (void)iflag, (void)icntl, (void)cntl;
    memset(info, 0, 20 * sizeof *info);
    for (int k = 0; k < *nz; k++)
        if (irn[k] < 1 || irn[k] > *n || icn[k] < 1 || icn[k] > *n) {
            info[0] = 1;
            return;
        }
    *nsteps = 1;
    *ops = 0;
    if (*n >= 2)
        ikeep[2 * *n] = 0; /* no pivot order yet (ma27bd_) */
    /* first guesses (Ipopt allocates 5 x these); bd asks for more if short */
    info[4] = 2 * *nz + 8 * *n + 64;
    info[5] = 2 * *nz + 8 * *n + 64;
}

/* the pivot order of K (n x n, the triplets irn, icn: 1-based): pos[i], the position of row i,
 * in [0, ns) for K11, ns + t for the t-th tail row; dg: K's diagonal. Returns nt (the tail's
 * size) or -1 (CAMD failed). */
static int order(int n, int nz, const int *irn, const int *icn, const double *dg, int *pos)
{
    int *deg = rtg_calloc((size_t)n, sizeof *deg);
    if (!deg)
        return -2;
    for (int k = 0; k < nz; k++) {
        int i = irn[k] - 1, j = icn[k] - 1;
        if (i != j)
            deg[i]++, deg[j]++;
    }
    /* tail: the dense rows */
    int nt = 0;
    for (int i = 0; i < n; i++)
        pos[i] = deg[i] > TAIL_DEG && nt < TAIL_MAX ? -2 - nt++ : -1;
    rtg_free(deg);
    int ns = n - nt;
    int *sidx = rtg_malloc((size_t)(ns > 0 ? ns : 1) * sizeof *sidx); /* reduced sparse index -> original */
    int *tidx = rtg_malloc((size_t)(nt > 0 ? nt : 1) * sizeof *tidx);
    int *red = rtg_malloc((size_t)n * sizeof *red);
    int *cp = rtg_calloc((size_t)ns + 1, sizeof *cp);
    if (!sidx || !tidx || !red || !cp) {
        rtg_free(sidx);
        rtg_free(tidx);
        rtg_free(red);
        rtg_free(cp);
        return -2;
    }
    for (int i = 0, s = 0; i < n; i++) {
        if (pos[i] <= -2) {
            tidx[-2 - pos[i]] = i;
            red[i] = -1;
        } else {
            red[i] = s;
            sidx[s++] = i;
        }
    }
    /* K11's full pattern (reduced indices) for CAMD */
    for (int k = 0; k < nz; k++) {
        int i = red[irn[k] - 1], j = red[icn[k] - 1];
        if (i >= 0 && j >= 0 && i != j)
            cp[i + 1]++, cp[j + 1]++;
    }
    for (int i = 0; i < ns; i++)
        cp[i + 1] += cp[i];
    int *ci = rtg_malloc((size_t)(cp[ns] > 0 ? cp[ns] : 1) * sizeof *ci);
    int *fill = rtg_malloc((size_t)(ns > 0 ? ns : 1) * sizeof *fill);
    if (ci && fill)
        memcpy(fill, cp, (size_t)ns * sizeof *fill);
    for (int k = 0; ci && fill && k < nz; k++) {
        int i = red[irn[k] - 1], j = red[icn[k] - 1];
        if (i >= 0 && j >= 0 && i != j) {
            ci[fill[i]++] = j;
            ci[fill[j]++] = i;
        }
    }
    rtg_free(fill);
    int *cset = rtg_malloc((size_t)(ns > 0 ? ns : 1) * sizeof *cset);
    for (int s = 0; cset && s < ns; s++)
        cset[s] = dg[sidx[s]] > 0 ? 0 : 1;
    int *perm = rtg_malloc((size_t)(ns > 0 ? ns : 1) * sizeof *perm); /* pivot k -> reduced index */
    double ctrl[CAMD_CONTROL];
    camd_defaults(ctrl);
    int crc = !ci || !fill || !cset || !perm ? CAMD_OUT_OF_MEMORY
              : ns > 0                       ? camd_order(ns, cp, ci, perm, ctrl, NULL, cset)
                                             : CAMD_OK;
    rtg_free(ci);
    rtg_free(cp);
    rtg_free(cset);
    if (crc == CAMD_OK || crc == CAMD_OK_BUT_JUMBLED) {
        for (int k = 0; k < ns; k++)
            pos[sidx[perm[k]]] = k;
        for (int t = 0; t < nt; t++)
            pos[tidx[t]] = ns + t;
    } else {
        nt = crc == CAMD_OUT_OF_MEMORY ? -2 : -1;
    }
    rtg_free(perm);
    rtg_free(red);
    rtg_free(sidx);
    rtg_free(tidx);
    return nt;
}

/* the factors' layout in IW and A (offsets in ints / doubles) */
enum { H_MAGIC, H_N, H_NS, H_NT, H_LNZ, H_LEN };

void ma27bd_(int *n, int *nz, const int *irn, const int *icn, double *a, int *la, int *iw, int *liw, int *ikeep,
             int *nsteps, int *maxfrt, int *iw1, int *icntl, double *cntl, int *info);
void ma27bd_(int *n_, int *nz_, const int *irn, const int *icn, double *a, int *la, int *iw, int *liw, int *ikeep,
             int *nsteps, int *maxfrt, int *iw1, int *icntl, double *cntl, int *info)
{
    (void)nsteps, (void)iw1, (void)icntl, (void)cntl;
    const int n = *n_, nz = *nz_;
    memset(info, 0, 20 * sizeof *info);
    double *dg = rtg_calloc((size_t)n, sizeof *dg);
    if (!dg) {
        info[0] = -1; /* (out of memory: Ipopt treats any other IFLAG < 0 as a fatal error) */
        return;
    }
    for (int k = 0; k < nz; k++)
        if (irn[k] == icn[k])
            dg[irn[k] - 1] += a[k];
    /* the pivot order: CAMD's, kept in IKEEP (pos[n], the rows' classes, a mark) while the
     * structure (ma27ad_ clears the mark) and the diagonal's signs stay */
    int *pos = ikeep, *cls = ikeep + n, nt;
    int same = n >= 2 && ikeep[2 * n] == MAGIC;
    for (int i = 0; same && i < n; i++) /* (the tail's classes do not matter: 2) */
        same = cls[i] == 2 || cls[i] == (dg[i] > 0);
    if (same) {
        nt = ikeep[2 * n + 1];
    } else {
        nt = order(n, nz, irn, icn, dg, pos);
        if (nt < 0) {
            info[0] = nt == -2 ? -1 : -5; /* (-5: not MA27's meaning; Ipopt treats it as singular) */
            rtg_free(dg);
            if (n >= 2)
                ikeep[2 * n] = 0;
            return;
        }
        for (int i = 0; i < n; i++)
            cls[i] = pos[i] >= n - nt ? 2 : dg[i] > 0;
        if (n >= 2) {
            ikeep[2 * n] = MAGIC;
            ikeep[2 * n + 1] = nt;
        }
    }
    int ns = n - nt;
    /* upper triangle of P K11 P^T (CSC), and K12 dense (ns x nt, column-major) */
    int *up = rtg_calloc((size_t)ns + 1, sizeof *up);
    for (int k = 0; up && k < nz; k++) {
        int i = pos[irn[k] - 1], j = pos[icn[k] - 1];
        if (i < ns && j < ns)
            up[(i > j ? i : j) + 1]++;
    }
    for (int i = 0; up && i < ns; i++)
        up[i + 1] += up[i];
    int unz = up ? up[ns] : 0;
    int *fill = rtg_malloc((size_t)(ns > 0 ? ns : 1) * sizeof *fill);
    int *ui = rtg_malloc((size_t)(unz > 0 ? unz : 1) * sizeof *ui);
    double *ux = rtg_malloc((size_t)(unz > 0 ? unz : 1) * sizeof *ux);
    double *k12 = rtg_calloc((size_t)ns * (size_t)nt + 1, sizeof *k12);
    double *s22 = rtg_calloc((size_t)nt * (size_t)nt + 1, sizeof *s22);
    int *lp = rtg_malloc(((size_t)ns + 1) * sizeof *lp), *parent = rtg_malloc(((size_t)ns + 1) * sizeof *parent),
        *lnzc = rtg_malloc(((size_t)ns + 1) * sizeof *lnzc), *flag = rtg_malloc(((size_t)ns + 1) * sizeof *flag);
    double *y = rtg_malloc(((size_t)ns + 1) * sizeof *y), *mag = rtg_calloc((size_t)ns + 1, sizeof *mag);
    int *pattern = rtg_malloc(((size_t)ns + 1) * sizeof *pattern);
    int lwork = 64 * (nt > 0 ? nt : 1);
    double *work = rtg_malloc((size_t)lwork * sizeof *work);
    if (!up || !fill || !ui || !ux || !k12 || !s22 || !lp || !parent || !lnzc || !flag || !y || !mag || !pattern ||
        !work) {
        info[0] = -1;
        goto out1;
    }
    memcpy(fill, up, (size_t)ns * sizeof *fill);
    for (int k = 0; k < nz; k++) {
        int i = pos[irn[k] - 1], j = pos[icn[k] - 1];
        if (i < ns && j < ns) {
            int c = i > j ? i : j, r = i > j ? j : i, q = fill[c]++;
            ui[q] = r;
            ux[q] = a[k];
        } else if (i < ns) {
            k12[(size_t)(j - ns) * (size_t)ns + (size_t)i] += a[k];
        } else if (j < ns) {
            k12[(size_t)(i - ns) * (size_t)ns + (size_t)j] += a[k];
        } else {
            s22[(size_t)(j - ns) * (size_t)nt + (size_t)(i - ns)] += a[k];
            if (i != j)
                s22[(size_t)(i - ns) * (size_t)nt + (size_t)(j - ns)] += a[k];
        }
    }
    /* symbolic */
    ldl_symbolic(ns, up, ui, lp, parent, lnzc, flag, NULL, NULL);
    int lnz = lp[ns];
    /* sizes */
    long need_iw = H_LEN + (long)n + (long)ns + 1 + lnz + nt;
    long need_a = (long)lnz + ns + (long)ns * nt + (long)nt * nt + 1;
    if (need_a < nz)
        need_a = nz;
    if (need_iw > *liw) {
        info[0] = -3;
        info[1] = (int)need_iw;
        goto out1;
    }
    if (need_a > *la) {
        info[0] = -4;
        info[1] = (int)need_a;
        goto out1;
    }
    {
        int *hd = iw, *ipos = iw + H_LEN, *ilp = ipos + n, *ili = ilp + ns + 1, *ipiv = ili + lnz;
        double *lx = a, *d = lx + lnz, *z = d + ns, *sf = z + (size_t)ns * (size_t)nt;
        memcpy(ilp, lp, ((size_t)ns + 1) * sizeof *lp);
        int done = ldl_numeric(ns, up, ui, ux, ilp, parent, lnzc, ili, lx, d, y, pattern, flag, NULL, NULL);
        hd[H_MAGIC] = MAGIC;
        hd[H_N] = n;
        hd[H_NS] = ns;
        hd[H_NT] = nt;
        hd[H_LNZ] = lnz;
        memcpy(ipos, pos, (size_t)n * sizeof *pos);
        int neg = 0, zero = 0;
        if (done < ns) {
            zero = ns - done;
        } else {
            /* a pivot is zero when it is cancellation's noise: d_k = K_kk - sum_j L_kj^2 d_j,
             * below PIV_REL of the terms' magnitudes (mag) */
            for (int k = 0; k < ns; k++)
                for (int q = up[k]; q < up[k + 1]; q++)
                    if (ui[q] == k)
                        mag[k] += fabs(ux[q]);
            for (int j = 0; j < ns; j++) {
                double dj = fabs(d[j]);
                for (int q = ilp[j]; q < ilp[j + 1]; q++)
                    mag[ili[q]] += lx[q] * lx[q] * dj;
            }
            for (int k = 0; k < ns; k++) {
                if (fabs(d[k]) <= PIV_REL * mag[k] || d[k] == 0)
                    zero++;
                else if (d[k] < 0)
                    neg++;
            }
        }
        if (!zero && nt > 0) {
            /* Z = K11^-1 K12, S = K22 - K12^T Z */
            for (int t = 0; t < nt; t++) {
                double *zt = z + (size_t)t * (size_t)ns;
                memcpy(zt, k12 + (size_t)t * (size_t)ns, (size_t)ns * sizeof *zt);
                ldl_lsolve(ns, zt, ilp, ili, lx);
                ldl_dsolve(ns, zt, d);
                ldl_ltsolve(ns, zt, ilp, ili, lx);
            }
            /* S's lower triangle (row t >= column u) only: dsytrf_ and
             * dsytrs_ ("L") read no other entry; the upper one is zeroed */
            double smag = 0; /* the largest magnitude of S's terms */
            for (int t = 0; t < nt; t++)
                for (int u = 0; u < nt; u++) {
                    if (u > t) {
                        sf[(size_t)u * (size_t)nt + (size_t)t] = 0.0;
                        continue;
                    }
                    const double *kt = k12 + (size_t)t * (size_t)ns, *zu = z + (size_t)u * (size_t)ns;
                    double acc = 0, mg = 0;
                    for (int s = 0; s < ns; s++) {
                        acc += kt[s] * zu[s];
                        mg += fabs(kt[s] * zu[s]);
                    }
                    double v = s22[(size_t)u * (size_t)nt + (size_t)t];
                    sf[(size_t)u * (size_t)nt + (size_t)t] = v - acc;
                    mg += fabs(v);
                    if (mg > smag)
                        smag = mg;
                }
            double tiny = PIV_REL * smag;
            int inf = 0;
            dsytrf_("L", &nt, sf, &nt, ipiv, work, &lwork, &inf);
            if (inf > 0) {
                zero++;
            } else {
                for (int t = 0; t < nt; t++) {
                    if (ipiv[t] > 0) {
                        double v = sf[(size_t)t * (size_t)nt + (size_t)t];
                        if (fabs(v) <= tiny)
                            zero++;
                        else if (v < 0)
                            neg++;
                    } else {
                        /* a 2 x 2 block (t, t+1): Bunch-Kaufman's have det < 0 */
                        double p = sf[(size_t)t * (size_t)nt + (size_t)t], q = sf[(size_t)(t + 1) * (size_t)nt + (size_t)t + 1],
                               r = sf[(size_t)t * (size_t)nt + (size_t)t + 1], det = p * q - r * r;
                        if (fabs(det) <= tiny * tiny)
                            zero++;
                        else if (det < 0)
                            neg++;
                        else if (p + q < 0)
                            neg += 2;
                        t++;
                    }
                }
            }
        }
        if (zero) {
            info[0] = 3;
            info[1] = n - zero;
        }
        info[14] = neg;
        *maxfrt = n + ns;
    }
out1:
    rtg_free(lp);
    rtg_free(parent);
    rtg_free(lnzc);
    rtg_free(flag);
    rtg_free(up);
    rtg_free(ui);
    rtg_free(ux);
    rtg_free(k12);
    rtg_free(s22);
    rtg_free(fill);
    rtg_free(y);
    rtg_free(mag);
    rtg_free(pattern);
    rtg_free(work);
    rtg_free(dg);
}

void ma27cd_(int *n, double *a, int *la, int *iw, int *liw, double *w, int *maxfrt, double *rhs, int *iw1,
             int *nsteps, int *icntl, double *cntl);
void ma27cd_(int *n_, double *a, int *la, int *iw, int *liw, double *w, int *maxfrt, double *rhs, int *iw1,
             int *nsteps, int *icntl, double *cntl)
{
    (void)la, (void)liw, (void)maxfrt, (void)iw1, (void)nsteps, (void)icntl, (void)cntl;
    int n = *n_, ns = iw[H_NS], nt = iw[H_NT], lnz = iw[H_LNZ];
    const int *ipos = iw + H_LEN;
    int *ilp = (int *)ipos + n, *ili = ilp + ns + 1, *ipiv = ili + lnz;
    double *lx = a, *d = lx + lnz, *z = d + ns, *sf = z + (size_t)ns * (size_t)nt;
    for (int i = 0; i < n; i++)
        w[ipos[i]] = rhs[i];
    double *b2 = w + ns, *y1 = w, *b1 = w + n; /* (W: MAXFRT = n + ns doubles, ma27bd_) */
    if (nt > 0)
        memcpy(b1, w, (size_t)ns * sizeof *b1);
    ldl_lsolve(ns, y1, ilp, ili, lx);
    ldl_dsolve(ns, y1, d);
    ldl_ltsolve(ns, y1, ilp, ili, lx);
    if (nt > 0) {
        for (int t = 0; t < nt; t++) {
            const double *zt = z + (size_t)t * (size_t)ns;
            double acc = 0;
            for (int s = 0; s < ns; s++)
                acc += zt[s] * b1[s];
            b2[t] -= acc;
        }
        int one = 1, inf = 0;
        dsytrs_("L", &nt, &one, sf, &nt, ipiv, b2, &nt, &inf);
        for (int t = 0; t < nt; t++) {
            const double *zt = z + (size_t)t * (size_t)ns;
            for (int s = 0; s < ns; s++)
                y1[s] -= zt[s] * b2[t];
        }
    }
    for (int i = 0; i < n; i++)
        rhs[i] = w[ipos[i]];
}
