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

/** @p v with @p decimals digits after the point (as "%.*f", in any locale). */
std::string fixed(double v, int decimals);
/**
 * @p v with @p precision significant digits, as "%.*g" writes it in the C
 * locale (exponent when it is below -4 or at least @p precision, trailing
 * zeros dropped), in any locale; "inf", "-inf" or "nan" if not finite.
 */
std::string general(double v, int precision = 6);
/**
 * The shortest text that reads back as exactly @p v (what "%.17g" is asked
 * for, without its noise: 0.1, not 0.10000000000000001), in any locale;
 * "inf", "-inf" or "nan" if not finite.
 */
std::string shortest(double v);
/** @p s padded with spaces on the right (left-aligned) to @p width. */
std::string pad(const std::string& s, std::size_t width);
/** @p s padded with spaces on the left (right-aligned) to @p width. */
std::string lpad(const std::string& s, std::size_t width);
/**
 * The one JSON writer of HAMMER's outputs (hammer-live's JSON lines,
 * hammer-eval's reports): strings escaped as RFC 8259 says (", \\ and the
 * control characters; \n, \r, \t, \b, \f short, the others \u00XX;
 * other bytes, UTF-8 included, as they are), numbers by std::to_chars
 * (never the locale's decimal comma), and null for a number that is not
 * finite (JSON has no NaN or infinity).
 */
void appendJsonString(std::string& out, const std::string& s);
/** @p v with @p decimals digits after the point, or null. */
void appendJsonNumber(std::string& out, double v, int decimals);
/** @p v with 6 significant digits (as "%.6g"), or null. */
void appendJsonNumber(std::string& out, double v);
/** A JSON string literal of @p s, quotes included (appendJsonString). */
std::string jsonString(const std::string& s);
/** A JSON number with 6 significant digits; "null" for NaN or an infinity. */
std::string num(double v);
/** @p s with &, <, > and " escaped for XML text and attributes. */
std::string xmlEscape(const std::string& s);

}  // namespace format
}  // namespace HAMMER
