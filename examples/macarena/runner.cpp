#include "macarena/runner.hpp"

#include <algorithm>
#include <array>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <iostream>
#include <ostream>

#include <hammer/errors.hpp>
#include <hammer/skeleton/angles.hpp>
#include <hammer/skeleton/readers.hpp>

#include "macarena/svg_plot.hpp"

#ifndef HAMMER_MACARENA_DATA_DIR
#define HAMMER_MACARENA_DATA_DIR "examples/data"
#endif

namespace HAMMER {
namespace macarena {

RobotPairs::~RobotPairs() = default;

namespace {

double ratio(std::size_t n, std::size_t d) {
  return d == 0 ? 0.0 : static_cast<double>(n) / static_cast<double>(d);
}

std::string percent(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.1f %%", 100.0 * v);
  return buffer;
}

std::string fixed(double v, int decimals) {
  char buffer[48];
  std::snprintf(buffer, sizeof buffer, "%.*f", decimals, v);
  return buffer;
}

std::string pad(const std::string& s, std::size_t width) {
  return s.size() >= width ? s : s + std::string(width - s.size(), ' ');
}

std::string padLeft(const std::string& s, std::size_t width) {
  return s.size() >= width ? s : std::string(width - s.size(), ' ') + s;
}

// "# macarena_performances: N" among the recording's comments, or -1.
int expectedPerformances(const std::vector<std::string>& comments) {
  static const std::string key = "macarena_performances:";
  for (const std::string& c : comments) {
    const std::size_t at = c.find(key);
    if (at == std::string::npos) continue;
    const char* begin = c.c_str() + at + key.size();
    char* end = nullptr;
    const long n = std::strtol(begin, &end, 10);
    if (end != begin && n >= 0) return static_cast<int>(n);
  }
  return -1;
}

// Index of the extra column @p name, or -1.
int columnIndex(const std::vector<std::string>& columns, const char* name) {
  const auto it = std::find(columns.begin(), columns.end(), name);
  return it == columns.end() ? -1 : static_cast<int>(it - columns.begin());
}

// Label counts of one interval, per arm and pose.
struct LabelCounts {
  std::array<std::array<std::size_t, kPoseCount>, 2> counts{};
  std::size_t labelledFrames = 0;

  void add(const Figure& f) {
    ++counts[0][poseIndex(f.left)];
    ++counts[1][poseIndex(f.right)];
    ++labelledFrames;
  }
  std::size_t max(std::size_t arm) const { return *std::max_element(counts[arm].begin(), counts[arm].end()); }
  Pose majority(std::size_t arm) const {
    const auto& c = counts[arm];
    return kPoses[static_cast<std::size_t>(std::max_element(c.begin(), c.end()) - c.begin())];
  }
  bool isMajority(std::size_t arm, Pose pose) const { return counts[arm][poseIndex(pose)] == max(arm); }
};

}  // namespace

double Accuracy::left() const { return ratio(leftCorrect, scored); }
double Accuracy::right() const { return ratio(rightCorrect, scored); }
double Accuracy::both() const { return ratio(bothCorrect, scored); }
double Accuracy::pose() const { return ratio(leftCorrect + rightCorrect, 2 * scored); }

MacarenaResult runMacarena(const MacarenaOptions& options, RobotPairs& robot, std::ostream& out) {
  if (options.interval == 0) throw UsageError("the decision interval must be at least one frame");
  std::unique_ptr<skeleton::SkeletonReader> reader = skeleton::openRecording(options.recording);

  MacarenaResult result;
  result.robot = robot.name();
  int leftColumn = -1;
  int rightColumn = -1;
  const auto* csv = dynamic_cast<const skeleton::CsvSkeletonReader*>(reader.get());
  if (csv != nullptr) {
    leftColumn = columnIndex(csv->extraColumns(), "left_pose");
    rightColumn = columnIndex(csv->extraColumns(), "right_pose");
    result.expectedPerformances = expectedPerformances(csv->comments());
  }
  result.labelled = leftColumn >= 0 && rightColumn >= 0;

  CoreOptions coreOptions;
  coreOptions.threads = options.threads;
  if (options.alwaysParallel) coreOptions.inlineThreshold = std::chrono::nanoseconds(0);
  const Core::Ptr core = Core::make(coreOptions);
  core->setConfidenceFunction(makeMacarenaConfidence(options.confidence));
  robot.registerPosePairs(*core);
  const StringVector registered = core->pairs();
  for (const std::string& name : allPairNames()) {
    if (std::find(registered.begin(), registered.end(), name) == registered.end()) {
      throw UsageError(robot.name() + " did not register the pose pair \"" + name + "\"");
    }
  }
  DanceOptions danceOptions;
  danceOptions.interval = options.interval;
  danceOptions.fsm = options.fsm;
  // The runner only reads. The plot wants each frame's confidences as the
  // step left them, before the dance model's reset: an observer added
  // before the dance model's runs first and takes them (by index, no map).
  std::vector<double> stepConfidences;
  Core* const stepped = core.get();
  core->addStepObserver(
      [&stepConfidences, stepped](const StepInfo&) { stepped->confidences(stepConfidences); });
  const DanceModel::Ptr dance = DanceModel::registerWith(*core, danceOptions);
  const StringVector pairNames = core->pairs();

  out << "HAMMER Macarena: " << robot.name() << " on " << options.recording << "\n"
      << "  " << core->pairCount() << " pairs in " << core->levels() << " levels, " << core->threads()
      << " thread(s), decision every " << options.interval << " frames\n";
  if (!result.labelled) out << "  (no left_pose/right_pose labels: accuracy not measured)\n";
  if (options.printTimeline) {
    out << "\n  #    frames        time (s)       left       right      "
        << (result.labelled ? "| truth left  truth right | correct" : "") << "\n";
  }

  ConfidencePlot plot(robot.name() + " - " + options.recording);
  LabelCounts counts;
  std::vector<double> times;
  skeleton::Skeleton frame;
  std::size_t reported = 0;

  while (reader->next(frame)) {
    times.push_back(frame.time);
    State::Ptr state;
    try {
      state = skeleton::armAngleState(frame);
    } catch (const skeleton::MissingJointError& e) {
      throw ParseError(reader->path(), reader->line(), 0,
                       std::string("frame without the arm angles: ") + e.what());
    }
    if (result.labelled) {
      const auto& values = csv->extraValues();
      Figure truth{Pose::Resting, Pose::Resting};
      const std::string& l = values[static_cast<std::size_t>(leftColumn)];
      const std::string& r = values[static_cast<std::size_t>(rightColumn)];
      if (!l.empty() || !r.empty()) {
        if (!tryParsePose(l, truth.left) || !tryParsePose(r, truth.right)) {
          throw ParseError(reader->path(), reader->line(), 0,
                           "bad pose label \"" + (tryParsePose(l, truth.left) ? r : l) + "\"");
        }
        counts.add(truth);
        plot.addTruth(truth);
      }
    }
    core->step(state);
    ++result.frames;
    ConfidenceMap confidences;
    for (std::size_t i = 0; i < pairNames.size(); ++i) confidences.emplace(pairNames[i], stepConfidences[i]);
    plot.addFrame(confidences);

    // The dance model decides at most once per step (on an interval's last frame).
    const std::vector<IntervalDecision> decided = dance->decisionsSince(result.intervals.size());
    if (decided.empty()) continue;
    const IntervalDecision& decision = decided.front();
    plot.addDecision(decision);

    IntervalResult interval;
    interval.decision = decision;
    interval.startTime = times[decision.firstFrame];
    interval.endTime = times[decision.lastFrame];
    interval.labelled = result.labelled && counts.labelledFrames == options.interval;
    if (interval.labelled) {
      interval.truth = {counts.majority(0), counts.majority(1)};
      interval.leftCorrect = counts.isMajority(0, decision.figure.left);
      interval.rightCorrect = counts.isMajority(1, decision.figure.right);
      ++result.accuracy.scored;
      result.accuracy.leftCorrect += interval.leftCorrect ? 1 : 0;
      result.accuracy.rightCorrect += interval.rightCorrect ? 1 : 0;
      result.accuracy.bothCorrect += interval.leftCorrect && interval.rightCorrect ? 1 : 0;
    }
    counts = LabelCounts();
    result.intervals.push_back(interval);

    if (options.printTimeline) {
      out << "  " << padLeft(std::to_string(decision.index), 3) << "  "
          << pad(std::to_string(decision.firstFrame) + "-" + std::to_string(decision.lastFrame), 12)
          << pad(fixed(interval.startTime, 2) + "-" + fixed(interval.endTime, 2), 15)
          << pad(poseName(decision.figure.left), 11) << pad(poseName(decision.figure.right), 11);
      if (interval.labelled) {
        out << "| " << pad(poseName(interval.truth.left), 12) << pad(poseName(interval.truth.right), 12)
            << "| " << (interval.leftCorrect ? "ok" : "NO") << ' ' << (interval.rightCorrect ? "ok" : "NO");
      }
      out << "\n";
    }
    const std::vector<DanceDetection> detections = dance->detections();
    for (; reported < detections.size(); ++reported) {
      const DanceDetection& d = detections[reported];
      plot.addDetection(d);
      out << "  >>> Macarena #" << d.number << " detected: frames " << d.firstFrame << "-" << d.lastFrame
          << " (" << fixed(times[d.firstFrame], 2) << "-" << fixed(times[d.lastFrame], 2) << " s), intervals "
          << d.firstInterval << "-" << d.lastInterval << "\n";
    }
  }
  result.skippedFrames = reader->skippedFrames();
  result.detections = dance->detections();

  out << "\n" << result.frames << " frames, " << result.intervals.size() << " intervals";
  const std::size_t trailing = result.frames % options.interval;
  if (trailing != 0) out << " (last " << trailing << " frames not decided)";
  if (result.skippedFrames != 0) out << ", " << result.skippedFrames << " untracked frames skipped";
  out << "\n";
  if (result.labelled) {
    const Accuracy& a = result.accuracy;
    out << "pose accuracy over " << a.scored << " labelled intervals: left " << percent(a.left()) << " ("
        << a.leftCorrect << "/" << a.scored << "), right " << percent(a.right()) << " (" << a.rightCorrect
        << "/" << a.scored << "), both arms " << percent(a.both()) << " (" << a.bothCorrect << "/" << a.scored
        << "), pose " << percent(a.pose()) << "\n";
  }
  out << "Macarena performances detected: " << result.detections.size();
  if (result.expectedPerformances >= 0) {
    out << " (the recording contains " << result.expectedPerformances << ")";
  }
  out << "\n";
  if (!options.svgPath.empty()) {
    plot.writeFile(options.svgPath);
    out << "confidence plot written to " << options.svgPath << "\n";
  }
  return result;
}

namespace {

std::size_t parseCount(const std::string& option, const char* text, std::size_t minimum) {
  char* end = nullptr;
  const unsigned long long v = std::strtoull(text, &end, 10);
  if (end == text || *end != '\0' || text[0] == '-' || v < minimum || v > 1000000) {
    throw UsageError(option + " expects a whole number >= " + std::to_string(minimum) + ", not \"" + text +
                     "\"");
  }
  return static_cast<std::size_t>(v);
}

}  // namespace

MacarenaOptions parseArguments(int argc, const char* const* argv, const std::string& defaultRecording) {
  MacarenaOptions options;
  options.recording = defaultRecording;
  bool haveRecording = false;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    const auto value = [&]() -> const char* {
      if (i + 1 >= argc) throw UsageError(arg + " expects a value");
      return argv[++i];
    };
    if (arg == "--threads") {
      options.threads = parseCount(arg, value(), 1);
    } else if (arg == "--interval") {
      options.interval = parseCount(arg, value(), 1);
    } else if (arg == "--svg") {
      options.svgPath = value();
    } else if (arg == "--quiet") {
      options.printTimeline = false;
    } else if (arg == "--help" || arg == "-h") {
      options.help = true;
    } else if (!arg.empty() && arg[0] == '-') {
      throw UsageError("unknown option " + arg);
    } else if (!haveRecording) {
      options.recording = arg;
      haveRecording = true;
    } else {
      throw UsageError("more than one recording given: " + arg);
    }
  }
  return options;
}

int macarenaMain(int argc, const char* const* argv, const std::string& program,
                 const std::function<std::unique_ptr<RobotPairs>()>& makeRobot) {
  MacarenaOptions options;
  try {
    options = parseArguments(argc, argv, defaultRecordingPath());
  } catch (const UsageError& e) {
    std::cerr << e.what() << "\n" << usage(argv[0]);
    return 2;
  }
  if (options.help) {
    std::cout << usage(argv[0]);
    return 0;
  }
  try {
    const std::unique_ptr<RobotPairs> robot = makeRobot();
    runMacarena(options, *robot, std::cout);
  } catch (const std::exception& e) {
    std::cerr << program << ": " << e.what() << "\n";
    return 1;
  }
  return 0;
}

std::string usage(const std::string& program) {
  return "usage: " + program +
         " [recording] [--threads N] [--svg out.svg] [--interval N] [--quiet] [--help]\n"
         "  recording   skeleton recording (own CSV, MSRC-12 or PRECOG);\n"
         "              default: " +
         defaultRecordingPath() +
         "\n"
         "  --threads   worker threads of the Core (default 1)\n"
         "  --svg       write the confidence plot to this file\n"
         "  --interval  frames per decision (default 15)\n"
         "  --quiet     print only the detections and the accuracy\n"
         "  --help      print this text and exit\n"
         "exit status: 0 on success, 1 if the recording cannot be read or a model fails, 2 on a bad\n"
         "command line\n";
}

std::string defaultRecordingPath() {
  return std::string(HAMMER_MACARENA_DATA_DIR) + "/macarena_synthetic.csv";
}

}  // namespace macarena
}  // namespace HAMMER
