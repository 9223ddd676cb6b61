#pragma once

// A program run by a test as a user runs it: forked and exec'd with its
// stdin, stdout and stderr on files or FIFOs, waited for with a limit, and
// killed if it outlives the test.

#include <fcntl.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

namespace HAMMER {
namespace testing {

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define HAMMER_TEST_SANITIZED 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer)
#define HAMMER_TEST_SANITIZED 1
#endif
#endif

// Bounds the memory of the calling (forked, not yet exec'd) process. A
// sanitized program reserves terabytes of shadow address space at start, so
// there an address-space limit would stop it before main(); the sanitizer's
// own resident-memory limit bounds it instead, and makes it exit with 86.
inline void limitMemory(rlim_t bytes) {
#ifdef HAMMER_TEST_SANITIZED
  const std::string limit = ":hard_rss_limit_mb=" + std::to_string(bytes >> 20) + ":exitcode=86";
  for (const char* name : {"ASAN_OPTIONS", "TSAN_OPTIONS"}) {
    const char* old = std::getenv(name);
    ::setenv(name, ((old != nullptr ? std::string(old) : std::string()) + limit).c_str(), 1);
  }
#else
  const rlimit limit{bytes, bytes};
  ::setrlimit(RLIMIT_AS, &limit);
#endif
}

// A program started with its stdin, stdout and stderr redirected to files
// (stdin: "" leaves it at /dev/null; a FIFO path works too, opened by the child).
class Program {
 public:
  using Clock = std::chrono::steady_clock;

  Program(const std::vector<std::string>& argv, const std::string& out, const std::string& err,
          const std::string& in = "/dev/null", rlim_t addressSpace = 0) {
    pid_ = ::fork();
    if (pid_ == 0) {
      if (addressSpace != 0) limitMemory(addressSpace);
      const int i = ::open(in.c_str(), O_RDONLY);
      const int o = ::open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      const int e = ::open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      if (i < 0 || o < 0 || e < 0) ::_exit(126);
      ::dup2(i, 0);
      ::dup2(o, 1);
      ::dup2(e, 2);
      std::vector<char*> args;
      args.reserve(argv.size() + 1);
      for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
      args.push_back(nullptr);
      ::execv(args[0], args.data());
      ::_exit(127);
    }
  }
  ~Program() {
    if (pid_ > 0 && !reaped_) {
      ::kill(pid_, SIGKILL);
      ::waitpid(pid_, nullptr, 0);
    }
  }
  pid_t pid() const { return pid_; }

  // Waits until the program has blocked SIGINT and SIGTERM (StopOnSignal
  // made), so that a signal sent now tests the program, not the loader.
  bool waitSignalsBlocked(std::chrono::seconds limit = std::chrono::seconds(20)) const {
    const auto until = Clock::now() + limit;
    while (Clock::now() < until) {
      std::ifstream status("/proc/" + std::to_string(pid_) + "/status");
      std::string line;
      while (std::getline(status, line)) {
        if (line.rfind("SigBlk:", 0) == 0) {
          const unsigned long long mask = std::strtoull(line.c_str() + 7, nullptr, 16);
          const unsigned long long wanted = (1ull << (SIGINT - 1)) | (1ull << (SIGTERM - 1));
          if ((mask & wanted) == wanted) return true;
        }
      }
      std::this_thread::yield();
    }
    return false;
  }

  // The exit status (-1: did not exit within @p limit, then killed; 128+n: killed by signal n).
  int wait(std::chrono::milliseconds limit = std::chrono::milliseconds(20000)) {
    const auto until = Clock::now() + limit;
    int status = 0;
    while (Clock::now() < until) {
      const pid_t r = ::waitpid(pid_, &status, WNOHANG);
      if (r == pid_) {
        reaped_ = true;
        return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
      }
      std::this_thread::yield();
    }
    return -1;
  }

 private:
  pid_t pid_ = -1;
  bool reaped_ = false;
};

}  // namespace testing
}  // namespace HAMMER
