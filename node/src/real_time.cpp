#include "wtim/node/real_time.h"

#include <sched.h>
#include <sys/mman.h>
#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace wtim::node {

std::vector<std::string> apply_process_real_time(const RealTimeSettings& rt) {
  std::vector<std::string> lines;
  if (rt.lock_memory && ::mlockall(MCL_CURRENT | MCL_FUTURE) != 0) {
    lines.push_back(std::string("[node] mlockall = true: ") + std::strerror(errno) +
                    " (needs CAP_IPC_LOCK or a large enough `ulimit -l`); running with pageable memory");
  }
  return lines;
}

std::vector<std::string> apply_thread_real_time(const RealTimeSettings& rt, pthread_t thread, const char* name) {
  std::vector<std::string> lines;
  if (rt.fifo_priority > 0) {
    sched_param p{};
    p.sched_priority = rt.fifo_priority;
    if (const int e = pthread_setschedparam(thread, SCHED_FIFO, &p); e != 0) {
      lines.push_back("[node] rt_priority = " + std::to_string(rt.fifo_priority) + " for thread " + name + ": " +
                      std::strerror(e) + " (needs CAP_SYS_NICE or an rtprio limit); running at the default priority");
    }
  }
  if (!rt.cpus.empty()) {
    cpu_set_t set;
    CPU_ZERO(&set);
    for (int cpu : rt.cpus) CPU_SET(cpu, &set);
    if (const int e = pthread_setaffinity_np(thread, sizeof set, &set); e != 0) {
      lines.push_back(std::string("[node] cpu_affinity for thread ") + name + ": " + std::strerror(e) +
                      " (a CPU this machine or cgroup does not have?); running on any CPU");
    }
  }
  return lines;
}

std::vector<std::string> set_calling_thread_nice(int nice, const std::string& what) {
  std::vector<std::string> lines;
  // On Linux a nice value belongs to a thread (its tid), not the process.
  const auto tid = static_cast<id_t>(::syscall(SYS_gettid));
  if (::setpriority(PRIO_PROCESS, tid, nice) != 0) {
    lines.push_back(what + " = " + std::to_string(nice) + ": " + std::strerror(errno) +
                    "; the thread runs at the default priority");
  }
  return lines;
}

std::vector<std::string> lower_estimation_priority(const RealTimeSettings& rt) {
  if (rt.estimation_nice <= 0) return {};
  return set_calling_thread_nice(rt.estimation_nice, "[node] estimation_nice");
}

}  // namespace wtim::node
