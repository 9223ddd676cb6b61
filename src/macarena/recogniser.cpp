#include <hammer/macarena/recogniser.hpp>

#include <algorithm>
#include <cmath>
#include <string>

#include <hammer/errors.hpp>
#include <hammer/skeleton/angles.hpp>
#include "util/format.hpp"

namespace HAMMER {
namespace macarena {

RobotPairs::~RobotPairs() = default;

void RobotPairs::registerScoredPosePairs(Core& core, const ConfidenceOptions&) { registerPosePairs(core); }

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
    : core_(makeCore(options)) {
  core_->setConfidenceFunction(makeMacarenaConfidence(options.confidence));
  if (options.poseSignals) {
    robot.registerPosePairs(*core_);
  } else {
    robot.registerScoredPosePairs(*core_, options.confidence);
  }
  const StringVector registered = core_->pairs();
  for (const std::string& name : allPairNames()) {
    if (std::find(registered.begin(), registered.end(), name) == registered.end()) {
      throw UsageError(robot.name() + " did not register the pose pair \"" + name + "\"");
    }
  }
  if (options.keepStepConfidences) {
    // Added before the dance model's ChildReset, so it runs first and sees
    // the values the decision was taken on.
    Core* const core = core_.get();
    core_->addStepObserver([this, core](const StepInfo&) { core->confidences(stepConfidences_); });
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
  if (!std::isfinite(frame.time) || (dance_->clock().frames() > 0 && frame.time < lastTime_)) {
    throw UsageError("frame time " + format::fixed(frame.time, 6) + " s is not after the previous frame's (" +
                     format::fixed(lastTime_, 6) + " s)");
  }
  State::Ptr state = skeleton::armAngleState(frame);
  state->put<double>(kTimeAspect, frame.time);
  lastTime_ = frame.time;
  core_->step(state);
}

}  // namespace macarena
}  // namespace HAMMER
