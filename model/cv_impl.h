/* cv_impl.h: small CVODES helpers shared by the model's integrators
 * (sim.c, cables.c). Private to model/. */
#ifndef RTG_CV_IMPL_H
#define RTG_CV_IMPL_H

/* Length of the error buffers the integrators keep. */
#define CRANE_CV_ERRLEN 512

/* CVodeGetReturnFlagName's text for flag, copied into buf (the SUNDIALS
 * string is malloc'ed and freed here). Returns buf. */
const char *crane_cv_flag_text(int flag, char buf[64]);

/* CVodeSetErrHandlerFn handler: data is a char[CRANE_CV_ERRLEN] that gets
 * CVODES's own message (the caller adds the context). */
void crane_cv_errhandler(int code, const char *module, const char *function, char *msg, void *data);

#endif
