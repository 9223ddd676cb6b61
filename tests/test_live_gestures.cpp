// hammer-live --models on real recordings: the learned gestures of a model
// file that hammer-train builds here from some MSRC-12 subjects
// (HAMMER_SHARED_DATA_DIR/msrc12, SOURCE.md there; skipped when the data is
// not there), run on the recordings of a subject the models never saw, give
// exactly the detections that hammer-eval --models counts for the same
// recording and file (its code: train::runLearned and train::learnedEvents on
// learned::loadDemonstration), in both confidence modes, with the Macarena
// recogniser running beside them or not; and its anticipation events are
// the announcements hammer-eval's anticipation figures count.
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <hammer/learned/model_file.hpp>
#include <hammer/learned/posterior.hpp>
#include <hammer/learned/recogniser.hpp>
#include <hammer/learned/training.hpp>

#include <hammer/train/learned_eval.hpp>
#include "support/text_file.hpp"

namespace HAMMER {
namespace {

namespace fs = std::filesystem;

const std::string kLive = HAMMER_LIVE;
const std::string kTrain = HAMMER_TRAIN;

std::string dataDir() { return std::string(HAMMER_SHARED_DATA_DIR) + "/msrc12"; }

std::string tempPath(const std::string& name) {
  return ::testing::TempDir() + "hammer_live_gestures_" + std::to_string(::getpid()) + "_" + name;
}

using testing::slurp;

// The recordings of MSRC-12 subject @p subject ("p06"), in name order.
std::vector<std::string> recordingsOf(const std::string& subject) {
  std::vector<std::string> out;
  for (const fs::directory_entry& e : fs::directory_iterator(dataDir())) {
    const std::string stem = e.path().stem().string();
    if (e.path().extension() == ".csv" && stem.size() > subject.size() &&
        stem.compare(stem.size() - subject.size() - 1, std::string::npos, "_" + subject) == 0) {
      out.push_back(e.path().string());
    }
  }
  std::sort(out.begin(), out.end());
  return out;
}

// The raw text of JSON field @p key of @p line ("" if absent): enough for
// the flat objects hammer-live writes.
std::string field(const std::string& line, const std::string& key) {
  const std::string tag = "\"" + key + "\":";
  const std::size_t at = line.find(tag);
  if (at == std::string::npos) return "";
  std::size_t begin = at + tag.size(), end = begin;
  if (line[begin] == '"') {
    end = line.find('"', begin + 1);
    return line.substr(begin + 1, end - begin - 1);
  }
  while (end < line.size() && line[end] != ',' && line[end] != '}') ++end;
  return line.substr(begin, end - begin);
}

struct Detection {
  std::string time;  // as the JSON line prints it (%.6f)
  std::string label;
};

bool operator==(const Detection& a, const Detection& b) { return a.time == b.time && a.label == b.label; }

std::ostream& operator<<(std::ostream& out, const Detection& d) { return out << d.label << " at " << d.time; }

struct LiveRun {
  std::vector<Detection> gestures;
  std::vector<Detection> anticipations;
  std::size_t decisions = 0;
  std::size_t macarenas = 0;
  std::string text;
};

LiveRun runLive(const std::string& recording, const std::string& models, const std::string& extra) {
  const std::string out = tempPath("events.jsonl"), err = tempPath("text.txt");
  const std::string command = "'" + kLive + "' '" + recording + "' --models '" + models + "' --events '" +
                              out + "' --quiet " + extra + " > '" + err + "' 2>&1";
  LiveRun r;
  EXPECT_EQ(std::system(command.c_str()), 0) << command;
  r.text = slurp(err);
  std::istringstream lines(slurp(out));
  for (std::string line; std::getline(lines, line);) {
    if (field(line, "kind") == "decision") ++r.decisions;
    if (field(line, "kind") == "anticipation") {
      EXPECT_NE(field(line, "lead_s"), "") << line;
      r.anticipations.push_back({field(line, "time"), field(line, "label")});
      continue;
    }
    if (field(line, "kind") != "detection") continue;
    if (field(line, "label") == "macarena") {
      ++r.macarenas;
      continue;
    }
    EXPECT_NE(field(line, "gesture"), "") << line;
    EXPECT_NE(field(line, "progress"), "") << line;
    r.gestures.push_back({field(line, "time"), field(line, "label")});
  }
  return r;
}

// @p recording read with @p models' features, and the models' pairs run over it.
struct OfflineRun {
  learned::Demonstration demo;
  train::LearnedTrace trace;
};
OfflineRun offlineRun(const std::string& recording, const learned::ModelSet& models) {
  learned::TrainOptions options;
  options.features = models.features;
  options.velocityFrames = models.velocityFrames;
  learned::CsvLabels labels;
  OfflineRun run{learned::loadDemonstration(recording, options, labels), {}};
  run.trace = train::runLearned(run.demo, models);
  return run;
}

// What hammer-eval --models decides on @p recording (tools/eval/report.cpp):
// in the probabilistic mode with a file that has a detector, its "learned +
// detector" events.
std::vector<Detection> evalRun(const std::string& recording, const learned::ModelSet& models,
                               train::LearnedMode mode) {
  const OfflineRun run = offlineRun(recording, models);
  const learned::Demonstration& demo = run.demo;
  const train::LearnedTrace& trace = run.trace;
  std::vector<train::Event> events =
      train::learnedEvents(trace, models, mode, train::decisionOf(models, mode));
  if (mode == train::LearnedMode::Probabilistic && !models.detector.empty())
    events = train::detectorModelEvents(demo, trace, models, events);
  std::vector<Detection> out;
  for (const train::Event& e : events) {
    std::string name;
    for (const learned::GestureTemplate& g : models.gestures) {
      if (g.label == e.gesture) name = g.name;
    }
    char time[64];
    std::snprintf(time, sizeof time, "%.6f", e.time);
    out.push_back({time, name});
  }
  return out;
}

// What hammer-eval's anticipation figures count on @p recording
// (train::anticipation): the AnticipationTrigger at its default level on
// the probabilistic posterior of the file's decision parameters.
std::vector<Detection> offlineAnticipations(const std::string& recording, const learned::ModelSet& models) {
  const train::LearnedTrace trace = offlineRun(recording, models).trace;
  std::vector<std::vector<double>> scores;
  train::learnedScores(trace, train::LearnedMode::Probabilistic,
                       train::decisionOf(models, train::LearnedMode::Probabilistic), scores);
  learned::AnticipationTrigger trigger(learned::triggerPhases(models), learned::templateDurations(models));
  std::vector<Detection> out;
  for (std::size_t f = 0; f < scores.size(); ++f) {
    const int pair = trigger.update(scores[f], trace.progress[f]);
    if (pair <= 0) continue;
    char time[64];
    std::snprintf(time, sizeof time, "%.6f", trace.times[f]);
    out.push_back({time, models.gestures[std::size_t(pair) - 1].name});
  }
  return out;
}

class LiveGestures : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    if (!fs::is_directory(dataDir())) return;
    // Three training subjects; p06 is held out.
    std::string command = "'" + kTrain + "'";
    for (const char* subject : {"p02", "p04", "p05"}) {
      for (const std::string& r : recordingsOf(subject)) command += " '" + r + "'";
    }
    models_ = tempPath("models.txt");
    plain_ = tempPath("models_no_detector.txt");
    const std::string log = " > '" + tempPath("train.txt") + "' 2>&1";
    ASSERT_EQ(std::system((command + " -o '" + models_ + "'" + log).c_str()), 0)
        << command << "\n"
        << slurp(tempPath("train.txt"));
    ASSERT_EQ(std::system((command + " --no-detector -o '" + plain_ + "'" + log).c_str()), 0)
        << command << "\n"
        << slurp(tempPath("train.txt"));
  }
  void SetUp() override {
    if (!fs::is_directory(dataDir())) GTEST_SKIP() << dataDir() << " is absent";
    ASSERT_TRUE(fs::exists(models_));
  }
  static std::string models_;  // with the action-point detector (hammer-train's default)
  static std::string plain_;   // without (--no-detector)
};

std::string LiveGestures::models_;
std::string LiveGestures::plain_;

TEST_F(LiveGestures, HeldOutSubjectGivesHammerEvalsDetectionsInBothModes) {
  const learned::ModelSet models = learned::readModelSet(models_);
  ASSERT_FALSE(models.detector.empty());
  const std::vector<std::string> heldOut = recordingsOf("p06");
  ASSERT_EQ(heldOut.size(), 6u);
  std::size_t total = 0;
  for (const std::string& recording : heldOut) {
    SCOPED_TRACE(recording);
    // hammer-eval takes a recording for one person throughout; the router
    // would take a tracking gap longer than its absence for the person
    // leaving and start a new bank, so the absence is set past any gap.
    const LiveRun probabilistic = runLive(recording, models_, "--absence 100000");
    EXPECT_EQ(probabilistic.gestures, evalRun(recording, models, train::LearnedMode::Probabilistic));
    // The Macarena recogniser kept running beside the gestures.
    EXPECT_GT(probabilistic.decisions, 0u);
    EXPECT_NE(probabilistic.text.find("Nao Macarena recogniser"), std::string::npos) << probabilistic.text;

    const LiveRun additive =
        runLive(recording, models_, "--absence 100000 --gesture-mode additive --no-macarena");
    EXPECT_EQ(additive.gestures, evalRun(recording, models, train::LearnedMode::Additive));
    EXPECT_EQ(additive.decisions, 0u);
    EXPECT_EQ(additive.macarenas, 0u);
    total += probabilistic.gestures.size() + additive.gestures.size();
  }
  // The comparison is not between two empty lists.
  EXPECT_GT(total, 30u);
}

TEST_F(LiveGestures, WithoutADetectorTheProbabilisticTriggerDecidesAlone) {
  const learned::ModelSet models = learned::readModelSet(plain_);
  ASSERT_TRUE(models.detector.empty());
  std::size_t total = 0;
  for (const std::string& recording : recordingsOf("p06")) {
    SCOPED_TRACE(recording);
    const LiveRun run = runLive(recording, plain_, "--absence 100000 --no-macarena");
    EXPECT_EQ(run.gestures, evalRun(recording, models, train::LearnedMode::Probabilistic));
    total += run.gestures.size();
  }
  EXPECT_GT(total, 15u);
}

TEST_F(LiveGestures, AnticipationEventsAreTheAnnouncementsHammerEvalMeasures) {
  const learned::ModelSet models = learned::readModelSet(models_);
  std::size_t total = 0;
  for (const std::string& recording : recordingsOf("p06")) {
    SCOPED_TRACE(recording);
    const LiveRun run = runLive(recording, models_, "--absence 100000 --no-macarena");
    EXPECT_EQ(run.anticipations, offlineAnticipations(recording, models));
    total += run.anticipations.size();
  }
  // The comparison is not between two empty lists.
  EXPECT_GT(total, 15u);
}

TEST_F(LiveGestures, AModelFileThatCannotBeReadNamesItsLineAndFailsAtOnce) {
  const std::string bad = tempPath("bad_models.txt");
  {
    std::ofstream out(bad);
    out << "hammer-gesture-models 1\nframe_period soon\n";
  }
  const std::string err = tempPath("bad.txt");
  const int status =
      std::system(("'" + kLive + "' - --models '" + bad + "' < /dev/null > '" + err + "' 2>&1").c_str());
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 1) << status;
  const std::string text = slurp(err);
  EXPECT_NE(text.find(bad + ":2:"), std::string::npos) << text;

  const int usage = std::system(("'" + kLive + "' - --no-macarena < /dev/null > '" + err + "' 2>&1").c_str());
  EXPECT_TRUE(WIFEXITED(usage) && WEXITSTATUS(usage) == 2) << usage;
  EXPECT_NE(slurp(err).find("--no-macarena"), std::string::npos);
}

}  // namespace
}  // namespace HAMMER
