#pragma once

// The whole text of a file, for the tests that read what a program wrote.

#include <fstream>
#include <sstream>
#include <string>

namespace HAMMER {
namespace testing {

/** The contents of @p path; empty if it cannot be read. */
inline std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace testing
}  // namespace HAMMER
