/* output.c: the trajectory CSV of ../shared/interfaces.md (the atomic
 * output files it is written into are util/out.c's). */
#include <stdio.h>

#include "crane.h"

void crane_csv_header(FILE *f)
{
    fputs("t,x_v,y_v,theta_v,x_T,l,r_x,r_y,theta_s,x_s,y_s,z_s,v_x_T,a_x_T,v_l,a_l\n", f);
}

void crane_csv_row(FILE *f, const crane_sample *s)
{
    fprintf(f, "%.6f", s->t);
    for (int i = 0; i < CRANE_NQ; i++) fprintf(f, ",%.9g", s->x[i]);
    for (int i = 0; i < 3; i++) fprintf(f, ",%.9g", s->p_s[i]);
    fprintf(f, ",%.9g,%.9g,%.9g,%.9g\n", s->x[CRANE_RATE(CRANE_X_T)], s->u[CRANE_X_T], s->x[CRANE_RATE(CRANE_L)],
            s->u[CRANE_L]);
}

