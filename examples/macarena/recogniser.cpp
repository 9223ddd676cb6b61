#include "macarena/recogniser.hpp"

#include <algorithm>

#include <hammer/errors.hpp>
#include <hammer/skeleton/angles.hpp>

namespace HAMMER {
namespace macarena {

RobotPairs::~RobotPairs() = default;

namespace {

Core::Ptr makeCore(const RecogniserOptions& options) {
  CoreOptions coreOptions;
  coreOptions.threads = options.threads;
  if (options.alwaysParallel) coreOptions.inlineThreshold = std::chrono::nanoseconds(0);
  return Core::make(coreOptions);
}

DanceOptions danceOptions(const RecogniserOptions& options) {
  DanceOptions dance;
  dance.interval = options.interval;
  dance.fsm = options.fsm;
  dance.history = options.history;
  return dance;
}

}  // namespace

MacarenaRecogniser::MacarenaRecogniser(RobotPairs& robot, const RecogniserOptions& options)
    : core_(makeCore(options)), clock_(options.interval) {
  core_->setConfidenceFunction(makeMacarenaConfidence(options.confidence));
  robot.registerPosePairs(*core_);
  const StringVector registered = core_->pairs();
  for (const std::string& name : allPairNames()) {
    if (std::find(registered.begin(), registered.end(), name) == registered.end()) {
      throw UsageError(robot.name() + " did not register the pose pair \"" + name + "\"");
    }
  }
  dance_ = DanceModel::registerWith(*core_, danceOptions(options));
  // The handlers run on a Core thread while step() waits for the step, so
  // the vectors are only ever touched by one thread at a time.
  dance_->setDecisionHandler([this](const IntervalDecision& d) { decisions_.push_back(d); });
  dance_->setHandler([this](const DanceDetection& d) { detections_.push_back(d); });
}

void MacarenaRecogniser::step(const skeleton::Skeleton& frame) {
  decisions_.clear();
  detections_.clear();
  State::Ptr state = skeleton::armAngleState(frame);
  state->put<double>(kTimeAspect, frame.time);
  // The dance model's clock sees the same timestamps in the same order, so
  // both agree on which frame opens an interval: the confidences restart
  // from zero for it, after the dance model has seen the previous step's.
  if (clock_.add(frame.time)) core_->resetConfidences();
  core_->step(state);
}

void MacarenaRecogniser::finish() {
  decisions_.clear();
  detections_.clear();
  clock_.finish();
  dance_->finish();
}

}  // namespace macarena
}  // namespace HAMMER
