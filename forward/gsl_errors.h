// GSL's default error handler aborts the process. capfit checks GSL's return codes instead, so
// every module that calls GSL switches the handler off first (once, process-wide, thread safe).
#ifndef CAPFIT_FORWARD_GSL_ERRORS_H_
#define CAPFIT_FORWARD_GSL_ERRORS_H_

#include <gsl/gsl_errno.h>

namespace capfit {

inline void SilenceGslErrors() {
  static const bool done = [] {
    gsl_set_error_handler_off();
    return true;
  }();
  (void)done;
}

}  // namespace capfit

#endif  // CAPFIT_FORWARD_GSL_ERRORS_H_
