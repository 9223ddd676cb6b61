#include <hammer/macarena/dance.hpp>

#include <boost/make_shared.hpp>

#include <cmath>
#include <string>

#include <hammer/errors.hpp>
#include "util/format.hpp"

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

IntervalClock::IntervalClock(double seconds) : seconds_(seconds) {
  if (!(seconds > 0) || !std::isfinite(seconds)) {
    throw UsageError("the decision interval must be a positive number of seconds");
  }
}

std::size_t IntervalClock::indexOf(double time) const {
  // The 1e-9 absorbs the rounding of times printed to the microsecond: a
  // frame stamped exactly on a boundary belongs to the later interval.
  return static_cast<std::size_t>(std::floor((time - origin_) / seconds_ + 1e-9));
}

IntervalClock::Close IntervalClock::add(double time) {
  if (!std::isfinite(time)) throw UsageError("frame time is not a finite number");
  if (frames_ == 0) origin_ = time;
  if (frames_ > 0) {
    if (time < lastTime_) {
      throw UsageError("frame time goes backwards: " + format::fixed(time, 6) + " s after " +
                       format::fixed(lastTime_, 6) + " s");
    }
    const double gap = time - lastTime_;
    if (gap > 0) {
      // One dropped frame doubles one gap: the shorter of the last two is the period.
      period_ = lastGap_ > 0 ? std::min(gap, lastGap_) : gap;
      lastGap_ = gap;
    }
  }
  std::size_t index = indexOf(time);
  // A frame of an interval already decided counts towards the next one.
  if (anyClosed_ && index <= closed_.index) index = closed_.index + 1;
  Close close = Close::None;
  if (openFrames_ > 0 && index != open_.index) {
    closed_ = open_;
    anyClosed_ = true;
    openFrames_ = 0;
    close = Close::BeforeThisFrame;
  }
  if (openFrames_ == 0) {
    open_ = IntervalDecision();
    open_.index = index;
    open_.firstFrame = frames_;
    open_.startTime = time;
  }
  open_.lastFrame = frames_;
  open_.endTime = time;
  ++openFrames_;
  ++frames_;
  lastTime_ = time;
  if (close == Close::None && period_ > 0 && indexOf(time + period_) > open_.index) {
    closed_ = open_;
    anyClosed_ = true;
    openFrames_ = 0;
    close = Close::AtThisFrame;
  }
  return close;
}

IntervalDecision decideInterval(const IntervalDecision& interval, const ConfidenceMap& confidences) {
  IntervalDecision d = interval;
  d.figure.left = bestPose(confidences, Arm::Left);
  d.figure.right = bestPose(confidences, Arm::Right);
  const double frames = static_cast<double>(d.lastFrame + 1 - d.firstFrame);
  d.leftConfidence = confidences.find(pairName(Arm::Left, d.figure.left))->second / frames;
  d.rightConfidence = confidences.find(pairName(Arm::Right, d.figure.right))->second / frames;
  return d;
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

// The dance pair predicts nothing: its confidence is not used. The Core
// asks every prediction for the pair's subscribed aspects, so it carries a
// time of 0.
class EmptyForwardModel : public ForwardModel {
 public:
  EmptyForwardModel() : ForwardModel("macarena_dance_forward"), empty_(makePrediction()) {}

 protected:
  State::KPtr execute(const Signals::KPtr& /*signals*/) override { return empty_; }

  static State::KPtr makePrediction() {
    State::Ptr state = State::make();
    state->put<double>(kTimeAspect, 0.0);
    return state;
  }

 private:
  State::KPtr empty_;
};

double noConfidence(const std::string&, const State&, const State&) { return 0.0; }

}  // namespace

DanceModel::DanceModel(const DanceOptions& options)
    : InverseModel(pairName(), StringVector{kTimeAspect}, allPairNames()),
      options_(options),
      timeKey_(kTimeAspect),
      clock_(options.interval),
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

void DanceModel::setDecisionHandler(const DecisionHandler& handler) {
  std::lock_guard<std::mutex> lock(mutex_);
  decisionHandler_ = handler;
}

std::vector<DanceDetection> DanceModel::detections() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return std::vector<DanceDetection>(detections_.begin(), detections_.end());
}

std::size_t DanceModel::detectionCount() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return detected_;
}

std::vector<IntervalDecision> DanceModel::decisions() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return std::vector<IntervalDecision>(decisions_.begin(), decisions_.end());
}

Signals::KPtr DanceModel::execute(const State::KPtr& current, const State::KPtr& /*target*/,
                                  const ConfidenceMap& dependencies) {
  switch (clock_.add(current->get<double>(timeKey_))) {
    case IntervalClock::Close::AtThisFrame:
      decide(clock_.closed(), dependencies);
      break;
    case IntervalClock::Close::BeforeThisFrame:
      // The interval ended before this frame: judged as after its last frame.
      decide(clock_.closed(), previous_);
      break;
    case IntervalClock::Close::None:
      break;
  }
  // Copy-assigning a map with the same keys reuses its nodes: no allocation per frame.
  previous_ = dependencies;
  return empty_;
}

std::size_t DanceModel::decisionCount() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return decided_;
}

std::vector<IntervalDecision> DanceModel::decisionsSince(std::size_t first) const {
  std::lock_guard<std::mutex> lock(mutex_);
  // decisions_ holds the last ones: decided_ - decisions_.size() are forgotten.
  const std::size_t forgotten = decided_ - decisions_.size();
  const std::size_t from = first > forgotten ? first - forgotten : 0;
  if (from >= decisions_.size()) return {};
  return std::vector<IntervalDecision>(decisions_.begin() + static_cast<std::ptrdiff_t>(from),
                                       decisions_.end());
}

std::uint64_t DanceModel::resets() const { return reset_ ? reset_->resets() : 0; }

void DanceModel::decide(const IntervalDecision& interval, const ConfidenceMap& confidences) {
  const IntervalDecision decision = decideInterval(interval, confidences);
  // Each interval is judged on its own frames: the pose pairs start again
  // from the initial confidence once this step is complete.
  if (reset_) reset_->request();
  const int before = fsm_.state();
  const bool complete = fsm_.feed(decision.figure);
  if (fsm_.state() == 1 && before != 1) {
    start_ = decision;
    confidenceSum_ = 0;
    confidenceCount_ = 0;
  }
  confidenceSum_ += 0.5 * (decision.leftConfidence + decision.rightConfidence);
  ++confidenceCount_;

  Handler handler;
  DecisionHandler decisionHandler;
  DanceDetection detection;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    decisionHandler = decisionHandler_;
    ++decided_;
    if (options_.history > 0) {
      decisions_.push_back(decision);
      if (decisions_.size() > options_.history) decisions_.pop_front();
    }
    if (complete) {
      detection.number = ++detected_;
      detection.firstInterval = start_.index;
      detection.lastInterval = decision.index;
      detection.firstFrame = start_.firstFrame;
      detection.lastFrame = decision.lastFrame;
      detection.startTime = start_.startTime;
      detection.endTime = decision.endTime;
      detection.confidence = confidenceSum_ / static_cast<double>(confidenceCount_);
      if (options_.history > 0) {
        detections_.push_back(detection);
        if (detections_.size() > options_.history) detections_.pop_front();
      }
      handler = handler_;
    }
  }
  // Outside the lock, so that a handler may call detections().
  if (decisionHandler) decisionHandler(decision);
  if (complete && handler) handler(detection);
}

}  // namespace macarena
}  // namespace HAMMER
