// A child process for the tools a HIL test drives (candump, canplayer, and
// later the plant and the node): started with its output in files, signalled,
// waited for, and killed if the test ends early.
#pragma once

#include <sys/types.h>

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace wtim::hil {

class ChildProcess {
 public:
  /// Starts argv[0] (searched in PATH) with stdout and stderr to the given
  /// files and stdin from /dev/null.  running() is false if it could not start;
  /// error() then says why.
  ChildProcess(const std::vector<std::string>& argv, const std::filesystem::path& stdout_path,
               const std::filesystem::path& stderr_path);
  ~ChildProcess();
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  bool running() const { return pid_ > 0 && !exited_; }
  const std::string& error() const { return error_; }

  /// Sends `signal_number` to a running child.
  void signal(int signal_number) const;

  /// Waits for the child to end; its exit code, 128 + the signal that ended
  /// it, or -1 if it never started.  Gives up after `timeout_ms` [ms] (a
  /// guard against a hung tool, not a timing check), kills it, and returns -2.
  int wait(int timeout_ms);

 private:
  pid_t pid_ = -1;
  bool exited_ = false;
  int status_ = -1;
  std::string error_;
};

/// Polls `condition` every few milliseconds until it holds or `timeout_ms`
/// [ms] passes; returns whether it held.  Again a hang guard only.
bool wait_until(const std::function<bool()>& condition, int timeout_ms);

}  // namespace wtim::hil
