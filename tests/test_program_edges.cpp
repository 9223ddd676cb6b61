// The programs at their edges, run as a user runs them: hammer-live
// stopped by real signals while it waits on a real FIFO or pipe, outputs
// written to /dev/full, an output named as an input, a clock that jumps
// inside a recording, input without one usable frame, a model file that
// names an unknown feature; hammer-eval and hammer-train on the same edges.

#include <gtest/gtest.h>

#include <fcntl.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <hammer/learned/model_file.hpp>
#include <hammer/skeleton/features.hpp>

#include "support/program.hpp"
#include "support/synthetic_models.hpp"
#include "support/text_file.hpp"

namespace {

using HAMMER::testing::lines;
using HAMMER::testing::Program;
using HAMMER::testing::slurp;
using Clock = std::chrono::steady_clock;

const std::string kLive = HAMMER_LIVE;
const std::string kEval = HAMMER_EVAL;
const std::string kTrain = HAMMER_TRAIN;
const std::string kSource = HAMMER_SOURCE_DIR;
const std::string kShipped = kSource + "/examples/data/macarena_synthetic.csv";
const std::string kMsrc12 = kSource + "/tests/data/msrc12_synthetic.csv";

std::string tempPath(const std::string& name) {
  return ::testing::TempDir() + "hammer_edges_" + std::to_string(::getpid()) + "_" + name;
}

void writeFile(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << text;
}

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

// Runs a program to its end; its exit status.
int runProgram(const std::vector<std::string>& argv, const std::string& out, const std::string& err,
               rlim_t addressSpace = 0) {
  Program p(argv, out, err, "/dev/null", addressSpace);
  return p.wait(std::chrono::milliseconds(120000));
}

// ------------------------------------------------------------ signals

// A FIFO the test writes to, open for writing only once open() is called.
class Fifo {
 public:
  explicit Fifo(const std::string& name) : path_(tempPath(name)) {
    ::unlink(path_.c_str());
    EXPECT_EQ(::mkfifo(path_.c_str(), 0600), 0);
  }
  ~Fifo() {
    if (fd_ >= 0) ::close(fd_);
    ::unlink(path_.c_str());
  }
  const std::string& path() const { return path_; }
  // Blocks until the reader has opened its end.
  void open() { fd_ = ::open(path_.c_str(), O_WRONLY); }
  void write(const std::string& text) {
    ASSERT_EQ(::write(fd_, text.data(), text.size()), static_cast<ssize_t>(text.size()));
  }

 private:
  std::string path_;
  int fd_ = -1;
};

// Sends @p signal and returns the exit status and how long the exit took.
std::pair<int, double> stopWith(Program& live, int signal) {
  const auto sent = Clock::now();
  ::kill(live.pid(), signal);
  const int status = live.wait(std::chrono::milliseconds(10000));
  return {status, std::chrono::duration<double, std::milli>(Clock::now() - sent).count()};
}

TEST(HammerLiveSignals, SigtermStopsItWaitingForAFifoWriter) {
  Fifo fifo("nowriter.fifo");
  const std::string out = tempPath("nowriter.txt");
  Program live({kLive, fifo.path()}, out, tempPath("nowriter.err"));
  ASSERT_TRUE(live.waitSignalsBlocked());
  const auto stop = stopWith(live, SIGTERM);
  EXPECT_EQ(stop.first, 0) << slurp(out);
  std::printf("stopped %.1f ms after SIGTERM (waiting for a writer)\n", stop.second);
  EXPECT_NE(slurp(out).find("0 frames"), std::string::npos) << slurp(out);
}

TEST(HammerLiveSignals, SigintStopsItWaitingForTheHeader) {
  Fifo fifo("noheader.fifo");
  const std::string out = tempPath("noheader.txt");
  Program live({kLive, fifo.path()}, out, tempPath("noheader.err"));
  ASSERT_TRUE(live.waitSignalsBlocked());
  fifo.open();
  fifo.write("# a comment, and no header yet\n");
  const auto stop = stopWith(live, SIGINT);
  EXPECT_EQ(stop.first, 0) << slurp(out);
  std::printf("stopped %.1f ms after SIGINT (format sniffing)\n", stop.second);
}

// The header and the first @p frames rows of the shipped recording.
std::string firstRows(std::size_t frames) {
  std::string text;
  std::size_t rows = 0;
  for (const std::string& line : lines(slurp(kShipped))) {
    if (!line.empty() && line[0] == '#') continue;
    if (rows++ > frames) break;
    text += line + "\n";
  }
  return text;
}

// Waits until @p path holds @p what (the program's output file).
bool waitFor(const std::string& path, const std::string& what) {
  const auto until = Clock::now() + std::chrono::seconds(20);
  while (Clock::now() < until) {
    if (slurp(path).find(what) != std::string::npos) return true;
    std::this_thread::yield();
  }
  return false;
}

void stopsBetweenLines(const std::string& name, int signal, bool stdinPipe) {
  Fifo fifo(name + ".fifo");
  const std::string out = tempPath(name + ".txt");
  const std::string events = tempPath(name + ".jsonl");
  std::vector<std::string> argv = {kLive, stdinPipe ? "-" : fifo.path(), "--events", events};
  Program live(argv, out, tempPath(name + ".err"), stdinPipe ? fifo.path() : "/dev/null");
  // The child opens a stdin FIFO before it runs hammer-live: the writer must come first then.
  if (stdinPipe) fifo.open();
  ASSERT_TRUE(live.waitSignalsBlocked());
  if (!stdinPipe) fifo.open();
  // 3 s of frames: decisions 0 to 4 are complete (0.5 s each); the writer stays.
  fifo.write(firstRows(90));
  // The events file is flushed line by line (the text, to a file, is not).
  ASSERT_TRUE(waitFor(events, "\"kind\":\"decision\",\"label\"")) << slurp(events);
  ASSERT_TRUE(waitFor(events, "\"index\":4,")) << slurp(events);
  const auto stop = stopWith(live, signal);
  EXPECT_EQ(stop.first, 0) << slurp(out);
  std::printf("stopped %.1f ms after signal %d (between lines)\n", stop.second, signal);
  const std::string text = slurp(out);
  // What was decided reached the events file, and the summary was written.
  const std::size_t decisions = count(text, "  decision ");
  EXPECT_GE(decisions, 5u) << text;
  EXPECT_EQ(count(slurp(events), "\"kind\":\"decision\""), decisions) << text;
  // The signal may come before the reader has taken the last of the 90 rows
  // from the pipe; the frames of the five decisions (to 2.47 s: 75) it has.
  const std::size_t summary = text.find("hammer-live: ", text.find("retired (end)"));
  ASSERT_NE(summary, std::string::npos) << text;
  const unsigned long frames = std::stoul(text.substr(summary + 13));
  EXPECT_GE(frames, 75u) << text;
  EXPECT_LE(frames, 90u) << text;
  EXPECT_NE(text.find(" frames, 1 bodies", summary), std::string::npos) << text;
  EXPECT_NE(text.find("body 0 retired (end)"), std::string::npos) << text;
}

TEST(HammerLiveSignals, SigtermStopsItBetweenLinesOfAFifoAndFlushesTheDecisions) {
  stopsBetweenLines("between", SIGTERM, false);
}

TEST(HammerLiveSignals, SigintStopsItBetweenLinesOfStdin) { stopsBetweenLines("stdin", SIGINT, true); }

// ------------------------------------------------------------ write errors

TEST(WriteErrors, HammerLiveEventsToAFullDiskFailNamingTheFile) {
  const std::string err = tempPath("full.err");
  EXPECT_EQ(runProgram({kLive, kShipped, "--events", "/dev/full", "--quiet"}, tempPath("full.out"), err), 1);
  EXPECT_NE(slurp(err).find("hammer-live: cannot write /dev/full"), std::string::npos) << slurp(err);
}

TEST(WriteErrors, HammerLiveTextToAFullDiskFails) {
  const std::string err = tempPath("fulltext.err");
  EXPECT_EQ(runProgram({kLive, kShipped, "--quiet"}, "/dev/full", err), 1);
  EXPECT_NE(slurp(err).find("cannot write stdout"), std::string::npos) << slurp(err);
}

TEST(WriteErrors, HammerEvalJsonAndTextToAFullDiskFail) {
  std::string err = tempPath("evalfull.err");
  EXPECT_EQ(runProgram({kEval, kMsrc12, "--json", "/dev/full"}, tempPath("evalfull.out"), err), 1);
  EXPECT_NE(slurp(err).find("cannot write /dev/full"), std::string::npos) << slurp(err);
  err = tempPath("evaltext.err");
  EXPECT_EQ(runProgram({kEval, kMsrc12}, "/dev/full", err), 1);
  EXPECT_NE(slurp(err).find("cannot write stdout"), std::string::npos) << slurp(err);
}

// ------------------------------------------------------------ an output that is an input

TEST(OutputIsInput, EveryProgramRefusesItAndTheInputSurvives) {
  const std::string recording = tempPath("input.csv");
  writeFile(recording, slurp(kShipped));
  const std::string err = tempPath("same.err");
  EXPECT_EQ(runProgram({kLive, recording, "--events", recording}, tempPath("same.out"), err), 2);
  EXPECT_NE(slurp(err).find("--events " + recording + " would overwrite the input"), std::string::npos)
      << slurp(err);
  // Another path to the same file.
  const std::string link = tempPath("link.csv");
  ::unlink(link.c_str());
  ASSERT_EQ(::symlink(recording.c_str(), link.c_str()), 0);
  EXPECT_EQ(runProgram({kLive, recording, "--events", link}, tempPath("same.out"), err), 2);
  EXPECT_EQ(slurp(recording), slurp(kShipped));

  const std::string msrc = tempPath("msrc.csv");
  const std::string labels = tempPath("msrc.tagstream");
  writeFile(msrc, slurp(kMsrc12));
  writeFile(labels, slurp(kSource + "/tests/data/msrc12_synthetic.tagstream"));
  EXPECT_EQ(runProgram({kEval, msrc, "--json", msrc}, tempPath("same.out"), err), 2);
  EXPECT_EQ(runProgram({kEval, msrc, "--svg", labels}, tempPath("same.out"), err), 2);
  EXPECT_NE(slurp(err).find("--svg " + labels + " would overwrite the input"), std::string::npos)
      << slurp(err);
  EXPECT_EQ(runProgram({kTrain, msrc, "-o", labels}, tempPath("same.out"), err), 2);
  EXPECT_EQ(runProgram({kTrain, msrc, "-o", msrc}, tempPath("same.out"), err), 2);
  EXPECT_EQ(slurp(msrc), slurp(kMsrc12));
  EXPECT_EQ(slurp(labels), slurp(kSource + "/tests/data/msrc12_synthetic.tagstream"));
}

// ------------------------------------------------------------ the clock of a recording

// The shipped recording with a `body` column of 0 (rows: header first).
std::vector<std::string> withBodyColumn() {
  std::vector<std::string> rows;
  for (const std::string& line : lines(slurp(kShipped))) {
    if (!line.empty() && line[0] == '#') continue;
    rows.push_back((rows.empty() ? "body," : "0,") + line);
  }
  return rows;
}

std::string runOnRows(const std::vector<std::string>& rows, const std::string& name) {
  const std::string input = tempPath(name + ".csv");
  std::string text;
  for (const std::string& r : rows) text += r + "\n";
  writeFile(input, text);
  const std::string out = tempPath(name + ".txt");
  EXPECT_EQ(runProgram({kLive, input, "--quiet"}, out, tempPath(name + ".err")), 0) << slurp(out);
  return slurp(out);
}

TEST(HammerLiveClock, OneRowFromTheFutureCostsThatRowOnly) {
  std::vector<std::string> rows = withBodyColumn();
  ASSERT_EQ(rows.size(), 1447u);
  // Row 700 again, stamped 10^9 s, inserted after it.
  std::string future = rows[700];
  const std::size_t a = future.find(',');
  const std::size_t b = future.find(',', a + 1);
  future = future.substr(0, a + 1) + "1e9" + future.substr(b);
  rows.insert(rows.begin() + 701, future);
  const std::string text = runOnRows(rows, "future");
  EXPECT_NE(text.find("1447 frames, 1 bodies, 96 decisions, 3 detections"), std::string::npos) << text;
  EXPECT_EQ(count(text, "off the body's clock"), 1u) << text;
}

TEST(HammerLiveClock, ARecordingPlayedTwiceGivesBothPerformances) {
  const std::vector<std::string> once = withBodyColumn();
  std::vector<std::string> twice = once;
  twice.insert(twice.end(), once.begin() + 1, once.end());
  const std::string text = runOnRows(twice, "twice");
  EXPECT_NE(text.find("2892 frames, 2 bodies, 192 decisions, 6 detections"), std::string::npos) << text;
  EXPECT_EQ(count(text, "clock jumped"), 1u) << text;
  EXPECT_NE(text.find("body 0 retired (clock-jump)"), std::string::npos) << text;
}

// ------------------------------------------------------------ input without a usable frame

TEST(HammerLiveInput, NoUsableFrameIsAFailure) {
  std::vector<std::string> rows = {withBodyColumn().front(), "0,1.0,not,a,frame", "0,garbage"};
  const std::string input = tempPath("garbage.csv");
  writeFile(input, rows[0] + "\n" + rows[1] + "\n" + rows[2] + "\n");
  const std::string out = tempPath("garbage.txt");
  EXPECT_EQ(runProgram({kLive, input}, out, tempPath("garbage.err")), 1) << slurp(out);
  EXPECT_NE(slurp(out).find(input + ": no usable frame"), std::string::npos) << slurp(out);
  EXPECT_NE(slurp(out).find("2 malformed lines skipped"), std::string::npos) << slurp(out);
}

// ------------------------------------------------------------ model files

// The synthetic model file of the unit tests, its feature named @p feature.
std::string modelFile(const std::string& name, const std::string& feature) {
  std::string path = tempPath(name);
  std::ofstream out(path);
  HAMMER::learned::writeModelSet(out, HAMMER::testing::raiseModels(feature));
  return path;
}

TEST(ModelFiles, AnUnknownFeatureFailsAtOnceNamingTheFileAndLine) {
  const std::string models = modelFile("unknown_feature.txt", "left_hand_fwd");
  const std::string out = tempPath("unknown.txt");
  const std::string err = tempPath("unknown.err");
  EXPECT_EQ(runProgram({kLive, kShipped, "--models", models}, out, err), 1);
  EXPECT_NE(slurp(err).find(models + ":6:9: unknown feature 'left_hand_fwd'"), std::string::npos)
      << slurp(err);
  EXPECT_EQ(count(slurp(out), "not used"), 0u);
  EXPECT_EQ(runProgram({kEval, kMsrc12, "--models", models}, out, err), 1);
  EXPECT_NE(slurp(err).find(models + ":6:9: unknown feature"), std::string::npos) << slurp(err);
  // The same file with a known feature runs.
  const std::string good = modelFile("known_feature.txt", HAMMER::skeleton::kRightHandAboveShoulder);
  EXPECT_EQ(runProgram({kLive, kShipped, "--models", good, "--quiet"}, out, err), 0) << slurp(err);
}

TEST(ModelFiles, AFileWithoutLineBreaksIsRefusedInBoundedMemory) {
  const std::string err = tempPath("zero.err");
  // 1 GiB of address space: reading /dev/zero to its end would need all of it.
  EXPECT_EQ(
      runProgram({kLive, kShipped, "--models", "/dev/zero"}, tempPath("zero.out"), err, rlim_t(1) << 30), 1);
  EXPECT_NE(slurp(err).find("/dev/zero:1:1048577: line longer than 1048576 bytes"), std::string::npos)
      << slurp(err);
}

}  // namespace
