#pragma once

/** @file
 * Resident memory of this process, for the soak programs (hammer_soak,
 * hammer_live_soak) and the memory benchmark: Linux only.
 */

#include <unistd.h>

#include <cstddef>
#include <fstream>

namespace HAMMER {
namespace tools {

/** Resident memory of this process, KiB (from /proc/self/statm; 0 if it cannot be read). */
inline std::size_t residentKiB() {
  std::ifstream statm("/proc/self/statm");
  std::size_t size = 0;
  std::size_t resident = 0;
  statm >> size >> resident;
  return resident * static_cast<std::size_t>(sysconf(_SC_PAGESIZE)) / 1024;
}

}  // namespace tools
}  // namespace HAMMER
