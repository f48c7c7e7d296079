/* Generated crane equations of motion (model/gen/gen_eom.py). Private to model/. */
#ifndef CRANE_EOM_GEN_H
#define CRANE_EOM_GEN_H

/* Parameters the generated code reads; SI units. */
typedef struct crane_gen_par {
    double m_s;     /* spreader mass, kg */
    double I_s;     /* spreader yaw inertia, kg m^2 */
    double g;       /* gravity, m/s^2 */
    double z_T;     /* trolley height, m */
    double R;       /* half diagonal of trolley and spreader, m */
    double D_r, D_alpha, D_theta; /* damping rates, 1/s */
    double eps;     /* regularisation of the radial/tangential split at r = 0, m */
} crane_gen_par;

#define CRANE_GEN_DECL(H) \
    void crane_gen_##H##_mb(const crane_gen_par *par, const double *x, const double *u, double *M, double *b); \
    void crane_gen_##H##_mb_jac(const crane_gen_par *par, const double *x, const double *u, double *M, \
                                double *b, double *dM, double *db, double *dbu); \
    void crane_gen_##H##_kin(const crane_gen_par *par, const double *x, double *ps, double *vs, double *E); \
    void crane_gen_##H##_kin_jac(const crane_gen_par *par, const double *x, double *dps, double *dvs);
CRANE_GEN_DECL(none)
CRANE_GEN_DECL(quad)
CRANE_GEN_DECL(exact)
#undef CRANE_GEN_DECL

#endif
