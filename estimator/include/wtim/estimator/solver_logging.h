// Ceres logs through glog.  A tool calls this first thing in main: glog then
// writes to stderr only (no log files in /tmp) and does not print "Logging
// before InitGoogleLogging() is written to STDERR" ahead of Ceres' messages.
#pragma once

namespace wtim::estimator {

void init_solver_logging(const char* argv0);

}  // namespace wtim::estimator
