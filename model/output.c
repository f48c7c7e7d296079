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


/* rtg plan's trajectory (issue 17): the columns above, then the gantry's
 * rates and accelerations (x_v, y_v in m/s, m/s^2; theta_v in rad/s,
 * rad/s^2), so that a 3D plan's every drive is in the file */
void crane_csv_header_gantry(FILE *f)
{
    fputs("t,x_v,y_v,theta_v,x_T,l,r_x,r_y,theta_s,x_s,y_s,z_s,v_x_T,a_x_T,v_l,a_l,v_x_v,a_x_v,v_y_v,a_y_v,v_theta_v,"
          "a_theta_v\n", f);
}

void crane_csv_row_gantry(FILE *f, const crane_sample *s)
{
    fprintf(f, "%.6f", s->t);
    for (int i = 0; i < CRANE_NQ; i++) fprintf(f, ",%.9g", s->x[i]);
    for (int i = 0; i < 3; i++) fprintf(f, ",%.9g", s->p_s[i]);
    fprintf(f, ",%.9g,%.9g,%.9g,%.9g", s->x[CRANE_RATE(CRANE_X_T)], s->u[CRANE_X_T], s->x[CRANE_RATE(CRANE_L)],
            s->u[CRANE_L]);
    for (int q = CRANE_X_V; q <= CRANE_THETA_V; q++) fprintf(f, ",%.9g,%.9g", s->x[CRANE_RATE(q)], s->u[q]);
    fputc('\n', f);
}
