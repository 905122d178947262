// The optional real-time settings of [node] (RealTimeSettings): locked
// memory for the process, SCHED_FIFO and a CPU set for the CAN and fast-path
// threads.  A process that may not use them (no CAP_SYS_NICE, no rtprio or
// memlock limit, a CPU it does not have) keeps running without them; each
// refusal comes back as one line for the user, naming the key and the fix.
#pragma once

#include <pthread.h>

#include <string>
#include <vector>

#include "wtim/node/node_config.h"

namespace wtim::node {

/// mlockall; the lines to print (empty: applied, or nothing asked).
std::vector<std::string> apply_process_real_time(const RealTimeSettings& rt);

/// The priority and the CPU set for one thread, named in the lines.
std::vector<std::string> apply_thread_real_time(const RealTimeSettings& rt, pthread_t thread, const char* name);

/// The calling thread's nice value: rt.estimation_nice, for the estimation thread.
std::vector<std::string> lower_estimation_priority(const RealTimeSettings& rt);

}  // namespace wtim::node
