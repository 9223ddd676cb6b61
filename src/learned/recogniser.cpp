#include <hammer/learned/recogniser.hpp>

namespace HAMMER {
namespace learned {

namespace {

Core::Ptr singleThreadCore() {
  CoreOptions options;
  options.threads = 1;
  return Core::make(options);
}

}  // namespace

// -------------------------------------------------------------- PairScorer

PairScorer::PairScorer(const ModelSet& models, ConfidenceMode mode)
    : core_(singleThreadCore()),
      // The additive mode's leak is the Core's decay rule: c <- leak c + gain.
      pairs_(*core_, models, mode, mode == ConfidenceMode::Additive ? models.decision.leak : 1.0),
      leak_(models.decision.leak),
      before_(pairs_.names().size(), 0.0),
      scores_(pairs_.names().size(), 0.0) {}

const std::vector<double>& PairScorer::step(const State::Ptr& state) {
  core_->step(state);
  core_->confidences(confidences_);
  if (pairs_.mode() == ConfidenceMode::Probabilistic) {
    // A probabilistic pair's confidence is its running log-evidence; the
    // increment is the log-likelihood of this frame.
    for (std::size_t i = 0; i < scores_.size(); ++i) {
      scores_[i] = confidences_[i] - before_[i];
      before_[i] = confidences_[i];
    }
  } else {
    for (std::size_t i = 0; i < scores_.size(); ++i) scores_[i] = confidences_[i] * (1.0 - leak_);
  }
  return scores_;
}

// ------------------------------------------------------------ the trigger

std::vector<double> triggerPhases(const ModelSet& models) {
  std::vector<double> phases(models.gestures.size() + 1, -1.0);
  for (std::size_t g = 0; g < models.gestures.size(); ++g) {
    if (models.gestures[g].reported) phases[g + 1] = models.gestures[g].actionPhase;
  }
  return phases;
}

TriggerOptions triggerOptions(const DecisionParameters& decision, ConfidenceMode mode) {
  TriggerOptions options;
  const bool probabilistic = mode == ConfidenceMode::Probabilistic;
  options.on = probabilistic ? decision.posteriorOn : decision.additiveOn;
  options.off = probabilistic ? decision.posteriorOff : decision.additiveOff;
  options.refractoryFrames = decision.refractoryFrames;
  return options;
}

// ------------------------------------------------------ GestureRecogniser

GestureRecogniser::GestureRecogniser(const ModelSet& models, ConfidenceMode mode)
    : states_(models.velocityFrames),
      scorer_(models, mode),
      posterior_(models.gestures.size() + 1, models.decision.switchProbability, models.decision.temperature),
      trigger_(triggerPhases(models), triggerOptions(models.decision, mode)) {}

bool GestureRecogniser::step(const skeleton::Skeleton& frame) {
  // Throws before anything changes if a joint is missing: the frame is not used.
  const State::Ptr state = states_.next(frame);
  const std::vector<double>& frameScores = scorer_.step(state);
  scores_ = mode() == ConfidenceMode::Probabilistic ? posterior_.update(frameScores) : frameScores;
  scorer_.progress(progress_);
  ++frames_;

  std::size_t lead = 0;
  for (std::size_t m = 1; m < scores_.size(); ++m) {
    if (scores_[m] > scores_[lead]) lead = m;
  }
  if (frames_ == 1 || lead != leader_) leadingSince_ = frame.time;
  leader_ = lead;

  const int fired = trigger_.update(scores_, progress_);
  if (fired <= 0) return false;
  const std::size_t pair = static_cast<std::size_t>(fired);
  detection_.gesture = pair - 1;
  detection_.time = frame.time;
  detection_.score = scores_[pair];
  detection_.progress = progress_[pair];
  // The trigger fires the leading pair only.
  detection_.leadingSince = leadingSince_;
  return true;
}

}  // namespace learned
}  // namespace HAMMER
