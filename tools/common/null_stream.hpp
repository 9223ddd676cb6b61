#pragma once

/** @file
 * A stream buffer that discards what is written: the soak and the live
 * benchmarks format hammer-live's JSON lines and text, so that their cost
 * is in the figures, without storing them.
 *
 *     NullBuffer nothing;
 *     std::ostream out(&nothing);
 *     live::JsonLinesSink json(out);
 *
 * Thread safety: none needed; it holds no state.
 */

#include <ios>
#include <streambuf>

namespace HAMMER {
namespace tools {

/** Accepts every character and keeps none. */
class NullBuffer : public std::streambuf {
 protected:
  int_type overflow(int_type c) override { return traits_type::not_eof(c); }
  std::streamsize xsputn(const char*, std::streamsize n) override { return n; }
};

}  // namespace tools
}  // namespace HAMMER
