#include "util/format.hpp"

#include <charconv>
#include <cmath>
#include <system_error>

namespace HAMMER {
namespace format {

namespace {

// Both to_chars forms write into a buffer this large: the longest double
// in fixed notation with the most decimals a caller asks for fits.
constexpr std::size_t kNumberBuffer = 400;

void appendFixed(std::string& out, double v, int decimals) {
  char buffer[kNumberBuffer];
  const std::to_chars_result r =
      std::to_chars(buffer, buffer + sizeof buffer, v, std::chars_format::fixed, decimals);
  if (r.ec != std::errc()) {
    // More decimals than the buffer holds: the shortest exact form instead.
    const std::to_chars_result shortest = std::to_chars(buffer, buffer + sizeof buffer, v);
    out.append(buffer, shortest.ptr);
    return;
  }
  out.append(buffer, r.ptr);
}

}  // namespace

std::string fixed(double v, int decimals) {
  std::string out;
  appendFixed(out, v, decimals);
  return out;
}

std::string general(double v, int precision) {
  char buffer[kNumberBuffer];
  const std::to_chars_result r =
      std::to_chars(buffer, buffer + sizeof buffer, v, std::chars_format::general, precision);
  return std::string(buffer, r.ptr);
}

std::string shortest(double v) {
  char buffer[kNumberBuffer];
  const std::to_chars_result r = std::to_chars(buffer, buffer + sizeof buffer, v);
  return std::string(buffer, r.ptr);
}

std::string pad(const std::string& s, std::size_t width) {
  return s.size() >= width ? s : s + std::string(width - s.size(), ' ');
}

std::string lpad(const std::string& s, std::size_t width) {
  return s.size() >= width ? s : std::string(width - s.size(), ' ') + s;
}

void appendJsonString(std::string& out, const std::string& s) {
  static const char* const hex = "0123456789abcdef";
  out += '"';
  for (const char c : s) {
    const unsigned char u = static_cast<unsigned char>(c);
    switch (c) {
      case '"':
        out += "\\\"";
        break;
      case '\\':
        out += "\\\\";
        break;
      case '\n':
        out += "\\n";
        break;
      case '\r':
        out += "\\r";
        break;
      case '\t':
        out += "\\t";
        break;
      case '\b':
        out += "\\b";
        break;
      case '\f':
        out += "\\f";
        break;
      default:
        if (u < 0x20) {
          out += "\\u00";
          out += hex[u >> 4];
          out += hex[u & 15];
        } else {
          out += c;
        }
    }
  }
  out += '"';
}

void appendJsonNumber(std::string& out, double v, int decimals) {
  if (!std::isfinite(v)) {
    out += "null";
    return;
  }
  appendFixed(out, v, decimals);
}

void appendJsonNumber(std::string& out, double v) {
  if (!std::isfinite(v)) {
    out += "null";
    return;
  }
  char buffer[kNumberBuffer];
  const std::to_chars_result r =
      std::to_chars(buffer, buffer + sizeof buffer, v, std::chars_format::general, 6);
  out.append(buffer, r.ptr);
}

std::string jsonString(const std::string& s) {
  std::string out;
  appendJsonString(out, s);
  return out;
}

std::string num(double v) {
  std::string out;
  appendJsonNumber(out, v);
  return out;
}

std::string xmlEscape(const std::string& s) {
  std::string r;
  for (char c : s) {
    switch (c) {
      case '&':
        r += "&amp;";
        break;
      case '<':
        r += "&lt;";
        break;
      case '>':
        r += "&gt;";
        break;
      case '"':
        r += "&quot;";
        break;
      default:
        r += c;
    }
  }
  return r;
}

}  // namespace format
}  // namespace HAMMER
