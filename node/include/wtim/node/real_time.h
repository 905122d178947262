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

/// The nice value of the feed-forward table's thread once it has built the
/// first table: the lowest.  A later table is a refresh the fast path can do
/// without for a while (each message names the estimate behind it,
/// traction_ff_t.soil_estimate_sequence), so it takes only the CPU that the
/// estimator, the CAN reader and the plant leave.  The first is built at the
/// estimator's nice: before it the fast path sends nothing.  At the
/// estimator's nice (5) it took half of the estimator's share whenever both
/// were busy: under TCG a table costs 0.3-0.9 s, a new one was asked for at
/// every estimate, and the estimator fell 4-12 s behind the bus (HIL
/// scenarios 4 and 6, 25 December).
constexpr int kFeedForwardTableNice = 19;

/// The calling thread's nice value (Linux: per thread).  Raising it needs no
/// privilege; a failure comes back as one line naming `what`.
std::vector<std::string> set_calling_thread_nice(int nice, const std::string& what);

}  // namespace wtim::node
