// The one text and JSON writer (src/util/format.hpp): what it writes is
// read back by an independent JSON parser (nlohmann-json), whatever the
// string and the number, and in any locale.
#include <gtest/gtest.h>

#include <clocale>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <string>

#include <nlohmann/json.hpp>

#include "util/format.hpp"

using namespace HAMMER;

namespace {

std::string object(const std::string& key, const std::string& text) {
  std::string out = "{";
  format::appendJsonString(out, key);
  out += ':';
  format::appendJsonString(out, text);
  return out + "}";
}

TEST(JsonString, EveryByteBelow0x80RoundTrips) {
  std::string all;
  for (int c = 1; c < 0x80; ++c) all += static_cast<char>(c);
  const nlohmann::json parsed = nlohmann::json::parse(object("all", all));
  EXPECT_EQ(parsed["all"].get<std::string>(), all);
}

TEST(JsonString, ShortEscapesAndUtf8AsItIs) {
  EXPECT_EQ(format::jsonString("a\"b\\c\nd\te\rf\bg\fh"), "\"a\\\"b\\\\c\\nd\\te\\rf\\bg\\fh\"");
  EXPECT_EQ(format::jsonString(std::string("\x01\x1f", 2)), "\"\\u0001\\u001f\"");
  const std::string utf8 = "ü → 手";
  EXPECT_EQ(format::jsonString(utf8), "\"" + utf8 + "\"");
  EXPECT_EQ(nlohmann::json::parse(object("k", utf8))["k"].get<std::string>(), utf8);
}

TEST(JsonNumber, ParsesBackAndNullForTheNotFinite) {
  for (const double v : {0.0, -0.0, 1.0, -2.5, 0.1, 1e-300, 1e300, 123456789.123, -7e-7}) {
    std::string six = "[";
    format::appendJsonNumber(six, v);
    six += ',';
    format::appendJsonNumber(six, v, 3);
    six += ']';
    const nlohmann::json parsed = nlohmann::json::parse(six);
    EXPECT_NEAR(parsed[0].get<double>(), v, std::fabs(v) * 1e-5) << six;
    EXPECT_NEAR(parsed[1].get<double>(), v, 0.0005 + std::fabs(v) * 1e-15) << six;
  }
  for (const double v : {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(),
                         -std::numeric_limits<double>::infinity()}) {
    std::string out;
    format::appendJsonNumber(out, v, 4);
    EXPECT_EQ(out, "null");
    EXPECT_EQ(format::num(v), "null");
    EXPECT_TRUE(nlohmann::json::parse(out).is_null());
  }
}

TEST(JsonNumber, TheFormsOfPrintf) {
  EXPECT_EQ(format::num(0.75), "0.75");
  EXPECT_EQ(format::num(1234567.0), "1.23457e+06");
  EXPECT_EQ(format::num(1e-5), "1e-05");
  EXPECT_EQ(format::fixed(10.5, 6), "10.500000");
  EXPECT_EQ(format::fixed(0.76149, 4), "0.7615");
  EXPECT_EQ(format::fixed(-0.004, 2), "-0.00");
}

// general() is "%g" and shortest() what "%.17g" is asked for, both of any
// locale: the texts of messages and of numbers passed on as arguments.
TEST(TextNumber, GeneralIsPrintfsG) {
  for (const double v : {0.0, 0.5, -2.25, 1234567.0, 1e-5, 123456.0, 0.0001, 1e300, 3.14159265358979}) {
    char printed[64];
    std::snprintf(printed, sizeof printed, "%g", v);
    EXPECT_EQ(format::general(v), printed) << v;
    std::snprintf(printed, sizeof printed, "%.3g", v);
    EXPECT_EQ(format::general(v, 3), printed) << v;
  }
  EXPECT_EQ(format::general(std::numeric_limits<double>::infinity()), "inf");
  EXPECT_EQ(format::general(-std::numeric_limits<double>::infinity()), "-inf");
}

TEST(TextNumber, ShortestReadsBackExactly) {
  EXPECT_EQ(format::shortest(0.1), "0.1");
  EXPECT_EQ(format::shortest(0.25), "0.25");
  EXPECT_EQ(format::shortest(1.0), "1");
  EXPECT_EQ(format::shortest(1e-7), "1e-07");
  for (const double v : {0.1, 1.0 / 3.0, 2.0 / 3.0 * 1e-300, 6.02214076e23, -0.0}) {
    EXPECT_EQ(std::strtod(format::shortest(v).c_str(), nullptr), v) << format::shortest(v);
  }
}

// In a locale with a decimal comma, printf writes "0,5": no JSON. The
// writer does not ask the locale.
TEST(JsonNumber, IgnoresADecimalCommaLocale) {
  const char* names[] = {"de_DE.UTF-8", "de_DE.utf8", "fr_FR.UTF-8", "fr_FR.utf8", "nl_NL.UTF-8"};
  const std::string before = std::setlocale(LC_NUMERIC, nullptr);
  const char* chosen = nullptr;
  for (const char* name : names) {
    if (std::setlocale(LC_NUMERIC, name) != nullptr) {
      chosen = name;
      break;
    }
  }
  if (chosen == nullptr) GTEST_SKIP() << "no decimal-comma locale installed on this machine";
  char printed[32];
  std::snprintf(printed, sizeof printed, "%.1f", 0.5);
  const std::string json = "[" + format::num(0.5) + "," + format::fixed(0.25, 2) + "]";
  const std::string text = format::general(0.5) + " " + format::shortest(0.125);
  std::setlocale(LC_NUMERIC, before.c_str());
  EXPECT_EQ(std::string(printed), "0,5") << chosen << " is not a decimal-comma locale";
  EXPECT_EQ(json, "[0.5,0.25]");
  EXPECT_EQ(text, "0.5 0.125");
}

}  // namespace
