// Regression tests of the fuzz targets: every committed seed of
// fuzz/corpus/<target>/ and every input a fuzzer once crashed on is run
// through the same harness the libFuzzer targets use (fuzz/fuzz_harness.hpp),
// in the ordinary build. The harness throws on any broken promise of the
// readers or of State; a test fails if anything escapes it.

#include <gtest/gtest.h>

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <vector>

#include "fuzz_edges.hpp"
#include "fuzz_harness.hpp"

namespace {

typedef int (*Harness)(const std::uint8_t*, std::size_t);

std::string readFile(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

std::size_t replayCorpus(const std::string& target, Harness harness) {
  const std::filesystem::path dir = std::filesystem::path(HAMMER_SOURCE_DIR) / "fuzz" / "corpus" / target;
  std::size_t inputs = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (!entry.is_regular_file()) continue;
    const std::string data = readFile(entry.path());
    SCOPED_TRACE(entry.path().string());
    EXPECT_NO_THROW(harness(reinterpret_cast<const std::uint8_t*>(data.data()), data.size()));
    ++inputs;
  }
  return inputs;
}

TEST(FuzzCorpus, CsvReader) { EXPECT_GT(replayCorpus("csv_reader", &HAMMER::fuzz::csvReader), 0u); }
TEST(FuzzCorpus, Msrc12Reader) { EXPECT_GT(replayCorpus("msrc12_reader", &HAMMER::fuzz::msrc12Reader), 0u); }
TEST(FuzzCorpus, PrecogReader) { EXPECT_GT(replayCorpus("precog_reader", &HAMMER::fuzz::precogReader), 0u); }
TEST(FuzzCorpus, Tagstream) { EXPECT_GT(replayCorpus("tagstream", &HAMMER::fuzz::tagstream), 0u); }
TEST(FuzzCorpus, State) { EXPECT_GT(replayCorpus("state", &HAMMER::fuzz::stateBuilder), 0u); }
TEST(FuzzCorpus, LiveLines) { EXPECT_GT(replayCorpus("live_lines", &HAMMER::fuzz::liveLines), 0u); }
TEST(FuzzCorpus, ModelFile) { EXPECT_GT(replayCorpus("model_file", &HAMMER::fuzz::modelFile), 0u); }

// The harness itself must catch a broken promise: a reader that returned a
// frame without tracked joints would be reported, not ignored.
TEST(FuzzHarness, ReportsBrokenPromises) {
  HAMMER::skeleton::Skeleton untracked;
  EXPECT_THROW(HAMMER::fuzz::checkFrame(untracked, 0.0, true), HAMMER::fuzz::InvariantViolation);
  HAMMER::skeleton::Skeleton far;
  far.set(HAMMER::skeleton::Joint::Head, {0, 0, 2 * HAMMER::skeleton::kMaxCoordinate});
  EXPECT_THROW(HAMMER::fuzz::checkFrame(far, 0.0, true), HAMMER::fuzz::InvariantViolation);
  HAMMER::skeleton::Skeleton early;
  early.set(HAMMER::skeleton::Joint::Head, {0, 0, 2});
  early.time = 1.0;
  EXPECT_THROW(HAMMER::fuzz::checkFrame(early, 2.0, false), HAMMER::fuzz::InvariantViolation);
  EXPECT_NO_THROW(HAMMER::fuzz::checkFrame(early, 1.0, false));
}

// A file with a `body` column interleaves the rows of several people in any
// order, and each person's order is its consumer's to check (the router:
// docs/recording_format.md). The harness once held such rows to one time
// order and the fuzzer found fuzz/corpus/csv_reader/interleaved_bodies_*;
// without the column the reader's own order is still held.
TEST(FuzzHarness, TimeOrderIsHeldOnlyWhereTheReaderPromisesIt) {
  const auto run = [](const std::string& text) {
    return HAMMER::fuzz::csvReader(reinterpret_cast<const std::uint8_t*>(text.data()), text.size());
  };
  EXPECT_NO_THROW(run("time,body,head_x,head_y,head_z\n1,7,0,0,2\n0,3,0,0,2\n0.5,7,0,0,2\n"));
  std::istringstream interleaved("time,body,head_x,head_y,head_z\n1,7,0,0,2\n0,3,0,0,2\n");
  HAMMER::skeleton::CsvSkeletonReader withBodies(interleaved, "interleaved");
  EXPECT_FALSE(HAMMER::fuzz::promisesTimeOrder(withBodies));
  std::istringstream single("time,head_x,head_y,head_z\n1,0,0,2\n");
  HAMMER::skeleton::CsvSkeletonReader oneBody(single, "single");
  EXPECT_TRUE(HAMMER::fuzz::promisesTimeOrder(oneBody));
}

// ------------------------------------------------ bad inputs beyond test_readers

// Rows of the bad-input list that tests/test_readers.cpp does not
// cover for every reader: PRECOG infinities, long lines and binary garbage,
// tagstream garbage and mixed line endings, all-untracked recordings.

using HAMMER::ParseError;
using HAMMER::skeleton::kMaxLineLength;

const std::string kPrecogHeader =
    "HipCenter; Spine; ShoulderCenter; Head; ShoulderLeft; ElbowLeft; WristLeft; HandLeft; "
    "ShoulderRight; ElbowRight; WristRight; HandRight; HipLeft; KneeLeft; AnkleLeft; FootLeft; "
    "HipRight; KneeRight; AnkleRight; FootRight";

// 20 fields "1 1 1" (field j starts at column 6j+1), then the label at column 121.
std::string precogRow(std::size_t j = 99, const std::string& field = "", const std::string& label = "0") {
  std::string row;
  for (std::size_t i = 0; i < 20; ++i) row += (i == j ? field : std::string("1 1 1")) + ";";
  return row + label;
}

std::string msrcZeroLine(std::uint64_t t) {
  std::string line = std::to_string(t);
  for (int i = 0; i < 80; ++i) line += " 0";
  return line;
}

struct BadRow {
  const char* what;
  int format;  // 0 PRECOG, 1 tagstream
  std::string text;
  std::size_t line;
  std::size_t column;
  const char* reason;
};

void parse(int format, const std::string& text, const std::string& name) {
  std::istringstream in(text);
  if (format == 0) {
    HAMMER::skeleton::PrecogReader reader(in, name);
    HAMMER::skeleton::Skeleton frame;
    while (reader.next(frame)) {
    }
  } else {
    HAMMER::skeleton::readTagstream(in, name);
  }
}

TEST(BadInputs, RowsBeyondTheReaderTable) {
  const std::string head = kPrecogHeader + "\n";
  const std::string tagHead = "XQPCTick;Tag\r\n";
  const std::vector<BadRow> rows = {
      {"precog +inf", 0, head + precogRow(5, "inf 1 1") + "\n", 2, 31, "finite"},
      {"precog -inf", 0, head + precogRow(5, "1 -inf 1") + "\n", 2, 33, "finite"},
      {"precog huge exponent", 0, head + precogRow(2, "1 1 1e400") + "\n", 2, 17, "out of range"},
      {"precog long line", 0, head + std::string(kMaxLineLength + 1, '1') + "\n", 2, kMaxLineLength + 1,
       "longer than"},
      {"precog binary header", 0, std::string("\x89PNG\r\n\x1a\n\0\0", 10), 1, 1, "HipCenter"},
      {"precog binary row", 0, head + std::string("\x89PNG\x1a\0\n", 7), 2, 1, "number"},
      {"precog label overflow", 0, head + precogRow(99, "", "99999999999999999999") + "\n", 2, 121, ""},
      {"tag binary garbage", 1, std::string("\x89PNG\r\n\x1a\n\0\0", 10), 1, 1, "header"},
      {"tag binary after header", 1, tagHead + "\x89PNG\r\n", 2, 1, ""},
      {"tag plus sign", 1, tagHead + "+5;G2  Duck\r\n", 2, 1, ""},
      {"tag unsorted after equal", 1, tagHead + "100;G2  Duck\n100;G2  Duck\n99;G2  Duck\n", 4, 1,
       "not sorted"},
  };
  for (const BadRow& row : rows) {
    SCOPED_TRACE(row.what);
    const std::string name = std::string("<") + row.what + ">";
    try {
      parse(row.format, row.text, name);
      ADD_FAILURE() << "no ParseError";
    } catch (const ParseError& e) {
      EXPECT_EQ(e.file(), name);
      EXPECT_EQ(e.line(), row.line) << e.what();
      EXPECT_EQ(e.column(), row.column) << e.what();
      EXPECT_NE(e.reason().find(row.reason), std::string::npos) << e.what();
    } catch (const std::exception& e) {
      ADD_FAILURE() << "wrong exception type: " << e.what();
    }
  }
  std::printf("%zu further malformed inputs checked\n", rows.size());
}

// Mixed line endings are accepted by every reader, line by line.
TEST(BadInputs, MixedLineEndingsAreRead) {
  {
    std::istringstream in(kPrecogHeader + "\r\n" + precogRow() + "\n" + precogRow(99, "", "1") + "\r\n" +
                          precogRow(99, "", "2"));
    HAMMER::skeleton::PrecogReader reader(in, "mixed.csv");
    HAMMER::skeleton::Skeleton frame;
    std::vector<int> labels;
    while (reader.next(frame)) labels.push_back(frame.label);
    EXPECT_EQ(labels, (std::vector<int>{0, 1, 2}));
  }
  {
    std::istringstream in("XQPCTick;Tag\n49875;G6  Shoot\r\n99750;G6  Shoot\n149625;G6  Shoot");
    const std::vector<HAMMER::skeleton::Tag> tags = HAMMER::skeleton::readTagstream(in, "mixed.tagstream");
    ASSERT_EQ(tags.size(), 3u);
    EXPECT_EQ(tags[1].timeUs, 2000);
    EXPECT_EQ(tags[2].name, "G6  Shoot");
  }
  {
    std::istringstream in("time,head_x,head_y,head_z\r\n0,1,2,3\n1,1,2,3\r\n2,1,2,3");
    HAMMER::skeleton::CsvSkeletonReader reader(in, "mixed.csv");
    HAMMER::skeleton::Skeleton frame;
    std::size_t frames = 0;
    while (reader.next(frame)) ++frames;
    EXPECT_EQ(frames, 3u);
  }
}

// Recordings in which nothing is ever tracked are valid and empty: every
// frame is skipped and counted (documented), none is returned.
TEST(BadInputs, AllUntrackedRecordingsAreSkippedAndCounted) {
  HAMMER::skeleton::Skeleton frame;
  {
    std::string zero;
    for (int i = 0; i < 20; ++i) zero += "0 0 0;";
    std::istringstream in(kPrecogHeader + "\n" + zero + "0\n" + zero + "3\n");
    HAMMER::skeleton::PrecogReader reader(in, "zeros.csv");
    EXPECT_FALSE(reader.next(frame));
    EXPECT_EQ(reader.skippedFrames(), 2u);
  }
  {
    std::istringstream in(msrcZeroLine(0) + "\r\n" + msrcZeroLine(33333) + "\r\n" + msrcZeroLine(66667) +
                          "\r\n");
    HAMMER::skeleton::Msrc12Reader reader(in, "zeros.csv");
    EXPECT_FALSE(reader.next(frame));
    EXPECT_EQ(reader.skippedFrames(), 3u);
  }
  {
    std::istringstream in(
        "time,head_x,head_y,head_z,left_hand_x,left_hand_y,left_hand_z\n0,,,,,,\n1,,,,,,\n");
    HAMMER::skeleton::CsvSkeletonReader reader(in, "untracked.csv");
    EXPECT_FALSE(reader.next(frame));
    EXPECT_EQ(reader.skippedFrames(), 2u);
  }
}

// Inputs the fuzzers found problems with (one test per finding).

}  // namespace
