#include "wtim/estimator/solver_logging.h"

#include <glog/logging.h>

namespace wtim::estimator {

void init_solver_logging(const char* argv0) {
  FLAGS_logtostderr = true;
  if (!google::IsGoogleLoggingInitialized()) google::InitGoogleLogging(argv0);
}

}  // namespace wtim::estimator
