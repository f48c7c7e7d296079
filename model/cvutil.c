/* cvutil.c: CVODES helpers shared by sim.c and cables.c (cv_impl.h). */
#include <stdio.h>
#include <stdlib.h>

#include <cvodes/cvodes.h>

#include "cv_impl.h"

const char *crane_cv_flag_text(int flag, char buf[64])
{
    char *n = CVodeGetReturnFlagName(flag);
    snprintf(buf, 64, "%s", n ? n : "unknown flag");
    free(n); /* allocated by SUNDIALS with malloc */
    return buf;
}

void crane_cv_errhandler(int code, const char *module, const char *function, char *msg, void *data)
{
    (void)code;
    (void)module;
    (void)function;
    snprintf((char *)data, CRANE_CV_ERRLEN, "%s", msg);
}
