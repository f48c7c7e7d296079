/* Test-only polar-coordinate crane model (model/gen/gen_polar.py). */
#ifndef POLAR_EOM_GEN_H
#define POLAR_EOM_GEN_H
typedef struct polar_par {
    double m_s, I_s, g, z_T, R, D_r, D_alpha, D_theta;
} polar_par;
void polar_gen_quad_mb(const polar_par *par, const double *x, const double *u, double *M, double *b);
void polar_gen_quad_ps(const polar_par *par, const double *x, double *ps);
void polar_gen_exact_mb(const polar_par *par, const double *x, const double *u, double *M, double *b);
void polar_gen_exact_ps(const polar_par *par, const double *x, double *ps);
#endif
