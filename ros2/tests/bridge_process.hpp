#pragma once

/** @file
 * hammer-ros2 as a child process of a test: started with posix_spawn, its
 * output captured in a file, stopped with SIGTERM (and SIGKILL if it does
 * not exit in time) by stop() or, whatever happens in the test, by the
 * destructor.
 *
 * Thread safety: one thread owns the object.
 */

#include <chrono>
#include <string>
#include <vector>

#include <sys/types.h>

namespace HAMMER {
namespace ros2 {
namespace peer {

class BridgeProcess {
 public:
  /**
   * Starts @p program with @p arguments, stdout and stderr to @p logPath.
   * @throws std::runtime_error if it cannot be started
   */
  BridgeProcess(const std::string& program, const std::vector<std::string>& arguments,
                const std::string& logPath);
  /** stop() */
  ~BridgeProcess();
  BridgeProcess(const BridgeProcess&) = delete;
  BridgeProcess& operator=(const BridgeProcess&) = delete;

  /**
   * Sends SIGTERM, waits up to @p grace for the exit, then SIGKILL.
   * @return the exit status as waitpid() reports it (-1 if already stopped)
   */
  int stop(std::chrono::milliseconds grace = std::chrono::milliseconds(5000));
  /** Sends SIGKILL (a crash: nothing is cleaned up) and reaps the process. */
  void kill();
  /** True if the process has exited (reaps it). */
  bool exited();
  /** What the process wrote so far. */
  std::string log() const;
  /**
   * CPU time the running process has used so far, user and system, all its
   * threads (/proc/PID/stat); 0 once it has exited.
   */
  double cpuSeconds() const;

 private:
  pid_t pid_ = -1;
  int status_ = -1;
  std::string logPath_;
};

/**
 * A DDS domain id no other test running now uses: from $HAMMER_ROS2_DOMAIN
 * (the test's range, default 100) and the process id, plus @p offset (0..1).
 */
unsigned privateDomain(unsigned offset);

}  // namespace peer
}  // namespace ros2
}  // namespace HAMMER
