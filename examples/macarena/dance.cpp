#include "macarena/dance.hpp"

#include <boost/make_shared.hpp>

#include <hammer/errors.hpp>

namespace HAMMER {
namespace macarena {

Pose bestPose(const ConfidenceMap& confidences, Arm arm) {
  Pose best = kPoses[0];
  double bestValue = 0;
  bool first = true;
  for (Pose pose : kPoses) {
    const std::string name = pairName(arm, pose);
    const auto it = confidences.find(name);
    if (it == confidences.end()) {
      throw UsageError("no confidence for the pose pair \"" + name + "\"");
    }
    // Strictly greater: ties go to the pose first in kPoses.
    if (first || it->second > bestValue) {
      best = pose;
      bestValue = it->second;
      first = false;
    }
  }
  return best;
}

IntervalDecider::IntervalDecider(std::size_t interval) : interval_(interval) {
  if (interval == 0) throw UsageError("the decision interval must be at least one frame");
}

bool IntervalDecider::add(const ConfidenceMap& confidences, IntervalDecision& decision) {
  ++frames_;
  if (frames_ % interval_ != 0) return false;
  decision.index = frames_ / interval_ - 1;
  decision.firstFrame = frames_ - interval_;
  decision.lastFrame = frames_ - 1;
  decision.figure.left = bestPose(confidences, Arm::Left);
  decision.figure.right = bestPose(confidences, Arm::Right);
  return true;
}

MacarenaFsm::MacarenaFsm(const FsmOptions& options) : options_(options) {}

void MacarenaFsm::reset() {
  state_ = -1;
  deviations_ = 0;
  completed_ = 0;
}

bool MacarenaFsm::feed(const Figure& figure) {
  const auto& steps = choreography();
  const int last = static_cast<int>(steps.size()) - 1;
  if (state_ >= 0 && state_ < last) {
    if (figure == steps[static_cast<std::size_t>(state_)]) {
      deviations_ = 0;
      return false;
    }
    if (figure == steps[static_cast<std::size_t>(state_) + 1]) {
      ++state_;
      deviations_ = 0;
      if (state_ == last) {
        ++completed_;
        return true;
      }
      return false;
    }
    if (deviations_ < options_.tolerance) {
      ++deviations_;
      return false;
    }
    // Too many wrong figures in a row: the performance is given up, and the
    // figure is judged as if the FSM had been idle.
  } else if (state_ == last && figure == steps[static_cast<std::size_t>(last)]) {
    return false;  // still on the hips after a complete performance
  }
  // Idle, done, or just given up: a performance starts with its first two figures.
  deviations_ = 0;
  if (figure == steps[0]) {
    state_ = 0;
  } else if (figure == steps[1]) {
    state_ = 1;
  } else {
    state_ = -1;
  }
  return false;
}

namespace {

// The dance pair predicts nothing: its confidence is not used.
class EmptyForwardModel : public ForwardModel {
 public:
  EmptyForwardModel() : ForwardModel("macarena_dance_forward"), empty_(State::make()) {}

 protected:
  State::KPtr execute(const Signals::KPtr& /*signals*/) override { return empty_; }

 private:
  State::KPtr empty_;
};

double noConfidence(const std::string&, const State&, const State&) { return 0.0; }

}  // namespace

DanceModel::DanceModel(const DanceOptions& options)
    : InverseModel(pairName(), StringVector(), allPairNames()),
      options_(options),
      decider_(options.interval),
      fsm_(options.fsm),
      empty_(Signals::make()) {}

DanceModel::Ptr DanceModel::registerWith(Core& core, const DanceOptions& options) {
  Ptr model = boost::make_shared<DanceModel>(options);
  PairOptions pair;
  pair.confidence = ConfidenceFunction(&noConfidence);
  core.registerPair(model, boost::make_shared<EmptyForwardModel>(), pair);
  model->reset_ = ChildReset::attach(core, model->dependencies());
  return model;
}

void DanceModel::setHandler(const Handler& handler) {
  std::lock_guard<std::mutex> lock(mutex_);
  handler_ = handler;
}

std::vector<DanceDetection> DanceModel::detections() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return detections_;
}

std::size_t DanceModel::detectionCount() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return detections_.size();
}

std::vector<IntervalDecision> DanceModel::decisions() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return decisions_;
}

std::vector<IntervalDecision> DanceModel::decisionsSince(std::size_t first) const {
  std::lock_guard<std::mutex> lock(mutex_);
  if (first >= decisions_.size()) return {};
  return std::vector<IntervalDecision>(decisions_.begin() + static_cast<std::ptrdiff_t>(first),
                                       decisions_.end());
}

std::size_t DanceModel::decisionCount() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return decisions_.size();
}

std::uint64_t DanceModel::resets() const { return reset_ ? reset_->resets() : 0; }

Signals::KPtr DanceModel::execute(const State::KPtr& /*current*/, const State::KPtr& /*target*/,
                                  const ConfidenceMap& dependencies) {
  IntervalDecision decision;
  if (!decider_.add(dependencies, decision)) return empty_;
  // Each interval is judged on its own frames: the pose pairs start again
  // from the initial confidence once this step is complete.
  if (reset_) reset_->request();

  const int before = fsm_.state();
  const bool complete = fsm_.feed(decision.figure);
  if (fsm_.state() == 1 && before != 1) {
    startInterval_ = decision.index;
    startFrame_ = decision.firstFrame;
  }

  Handler handler;
  DanceDetection detection;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    decisions_.push_back(decision);
    if (complete) {
      detection.number = detections_.size() + 1;
      detection.firstInterval = startInterval_;
      detection.lastInterval = decision.index;
      detection.firstFrame = startFrame_;
      detection.lastFrame = decision.lastFrame;
      detections_.push_back(detection);
      handler = handler_;
    }
  }
  // Outside the lock, so that a handler may call detections().
  if (complete && handler) handler(detection);
  return empty_;
}

}  // namespace macarena
}  // namespace HAMMER
