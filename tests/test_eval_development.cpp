// hammer-eval on the development recordings (MSRC-12: twelve subjects, see
// ../shared/data/msrc12/SOURCE.md; PRECOG persons 1-4), read from
// HAMMER_SHARED_DATA_DIR. Skipped when the data is not there. The threshold
// is the acceptance level of the evaluation (docs/evaluation.md), not a
// measured figure.
#include <gtest/gtest.h>

#include <filesystem>
#include <iostream>
#include <sstream>

#include "report.hpp"

using namespace HAMMER::eval;

namespace {

std::string dataDir(const char* name) { return std::string(HAMMER_SHARED_DATA_DIR) + "/" + name; }

}  // namespace

TEST(EvalDevelopment, Msrc12MacroF1AtTightToleranceIsAtLeast060) {
  const std::string dir = dataDir("msrc12");
  if (!std::filesystem::is_directory(dir)) GTEST_SKIP() << dir << " is absent";
  const RunReport r = evaluate({dir});
  std::ostringstream text;
  writeText(text, r);
  std::cout << text.str();
  EXPECT_TRUE(r.skipped.empty());
  // SOURCE.md: 12 subjects x 6 gestures, 743 action points.
  ASSERT_EQ(r.msrc12.recordings.size(), 72u);
  EXPECT_EQ(r.msrc12.tight.items(), 743u);
  EXPECT_EQ(r.msrc12.tight.scoredGestures(), (std::vector<int>{1, 4, 6, 8, 9, 10}));
  EXPECT_GE(r.msrc12.tight.macroF1(), 0.60);
  // A wider tolerance can only match more.
  EXPECT_GE(r.msrc12.loose.truePositives(), r.msrc12.tight.truePositives());
}

TEST(EvalDevelopment, ResultsDoNotDependOnTheThreadCount) {
  const std::string dir = dataDir("msrc12");
  if (!std::filesystem::is_directory(dir)) GTEST_SKIP() << dir << " is absent";
  RunOptions one, two;
  two.threads = 2;
  std::ostringstream a, b;
  writeJson(a, evaluate({dir}, one));
  writeJson(b, evaluate({dir}, two));
  EXPECT_EQ(a.str(), b.str());
}

TEST(EvalDevelopment, PrecogReportCoversEveryStrikeSegment) {
  const std::string dir = dataDir("precog2016");
  if (!std::filesystem::is_directory(dir)) GTEST_SKIP() << dir << " is absent";
  const RunReport r = evaluate({dir});
  std::ostringstream text;
  writeText(text, r);
  std::cout << text.str();
  EXPECT_TRUE(r.skipped.empty());
  ASSERT_EQ(r.precog.recordings.size(), 24u);
  // Two arm strikes in each of the 6 sequence scripts (SOURCE.md), 4 persons.
  EXPECT_EQ(r.precog.tight.items(), 48u);
  EXPECT_EQ(r.precog.frames.scored + r.precog.frames.otherFrames, 5087u);
}
