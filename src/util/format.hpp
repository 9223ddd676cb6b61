#pragma once
/** @file
 * Text formatting shared by the reports of hammer-eval and the plots of the
 * examples (internal: not installed). Every function is independent of the
 * stream state and of the locale.
 */
#include <cstddef>
#include <string>

namespace HAMMER {
namespace format {

/** @p v with @p decimals digits after the point ("%.*f"). */
std::string fixed(double v, int decimals);
/** @p s padded with spaces on the right (left-aligned) to @p width. */
std::string pad(const std::string& s, std::size_t width);
/** @p s padded with spaces on the left (right-aligned) to @p width. */
std::string lpad(const std::string& s, std::size_t width);
/** A JSON string literal of @p s, quotes included. */
std::string jsonString(const std::string& s);
/** A JSON number with 6 significant digits; "null" for NaN or an infinity. */
std::string num(double v);
/** @p s with &, <, > and " escaped for XML text and attributes. */
std::string xmlEscape(const std::string& s);

}  // namespace format
}  // namespace HAMMER
