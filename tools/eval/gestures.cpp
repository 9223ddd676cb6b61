#include "gestures.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>

#include <hammer/skeleton/angles.hpp>
#include <hammer/skeleton/features.hpp>

namespace HAMMER {
namespace eval {

namespace {

// Trunk length (shoulder midpoint to hip midpoint) of a typical adult in the
// development data; the key poses below are written in metres for such a
// person and divided by it, so that the models compare trunk-relative values.
constexpr double kReferenceTrunk = 0.38;
// Shorter than this (metres), the trunk is taken as mis-tracked and the
// reference is used instead.
constexpr double kMinTrunk = 0.15;

constexpr double m(double metres) { return metres / kReferenceTrunk; }

AspectTarget length(const char* aspect, double keyMetres, double toleranceMetres) {
  AspectTarget t;
  t.aspect = aspect;
  t.key = m(keyMetres);
  t.tolerance = m(toleranceMetres);
  return t;
}

AspectTarget angle(const char* aspect, double key, double tolerance) {
  AspectTarget t;
  t.aspect = aspect;
  t.key = key;
  t.tolerance = tolerance;
  t.scaled = false;
  return t;
}

GestureModel model(const std::string& name, int gesture, std::vector<AspectTarget> targets,
                   bool reported = true) {
  GestureModel g;
  g.name = name;
  g.gesture = gesture;
  g.reported = reported;
  g.targets = std::move(targets);
  return g;
}

// Sets the gain of every aspect of @p g: how fast the pair expects the
// person to close on the key pose.
void setGain(GestureModel& g, double gain) {
  for (AspectTarget& t : g.targets) t.gain = gain;
}

double trunkOf(const State& s) {
  static const AspectKey key(skeleton::kTrunkLength);
  const double t = s.get<double>(key);
  return t >= kMinTrunk ? t : kReferenceTrunk;
}

struct ResolvedTarget {
  AspectTarget target;
  AspectKey key;
};

std::vector<ResolvedTarget> resolve(const GestureModel& g) {
  std::vector<ResolvedTarget> r;
  for (const AspectTarget& t : g.targets) r.push_back({t, AspectKey(t.aspect)});
  return r;
}

// The inverse model of a pair: commands each aspect a fraction of the way to
// the key pose. It has memory only for sequential gestures (frames since the
// first phase was seen), hence a subclass rather than a SimpleInverseModel.
class PoseInverse : public InverseModel {
 public:
  PoseInverse(const GestureModel& g, const StringVector& subscriptions, double leak)
      : InverseModel(g.name, subscriptions, g.after.empty() ? StringVector() : StringVector{g.after}),
        model_(g),
        targets_(resolve(g)),
        leak_(leak) {}

 protected:
  Signals::KPtr execute(const State::KPtr& current, const State::KPtr&,
                        const ConfidenceMap& dependencies) override {
    bool armed = true;
    if (!model_.after.empty()) {
      const double firstPhase = dependencies.at(model_.after) * (1.0 - leak_);
      if (firstPhase >= model_.afterLevel) {
        sinceFirstPhase_ = 0;
      } else if (sinceFirstPhase_ <= model_.armedFrames) {
        ++sinceFirstPhase_;
      }
      armed = sinceFirstPhase_ <= model_.armedFrames;
    }
    static const AspectKey trunkKey(skeleton::kTrunkLength);
    const double trunk = trunkOf(*current);
    Signals::Ptr s = Signals::make();
    s->put<double>(trunkKey, current->get<double>(trunkKey));
    for (const ResolvedTarget& t : targets_) {
      const double scale = t.target.scaled ? trunk : 1.0;
      const double a = current->get<double>(t.key);
      // Unarmed, the model commands a pose ten tolerances away: the person
      // will not go there, so the pair gains (almost) nothing.
      const double key = armed ? t.target.key * scale : a + 10.0 * t.target.tolerance * scale;
      s->put<double>(t.key, a + t.target.gain * (key - a));
    }
    return s;
  }

 private:
  GestureModel model_;
  std::vector<ResolvedTarget> targets_;
  double leak_;
  std::size_t sinceFirstPhase_ = std::numeric_limits<std::size_t>::max() / 2;
};

// The forward model: the body follows the command (predicted = commanded).
State::KPtr followCommand(const Signals::KPtr& signals) {
  State::Ptr s = State::make();
  for (const std::string& name : signals->names()) s->put<double>(name, signals->get<double>(name));
  return s;
}

ConfidenceFunction poseConfidence(const GestureModel& g) {
  const std::vector<ResolvedTarget> targets = resolve(g);
  return [targets](const std::string&, const State& actual, const State& predicted) {
    const double trunk = trunkOf(actual);
    double sum = 0;
    for (const ResolvedTarget& t : targets) {
      const double scale = t.target.scaled ? trunk : 1.0;
      const double z = (actual.get<double>(t.key) - predicted.get<double>(t.key)) /
                       (t.target.gain * t.target.tolerance * scale);
      sum += z * z;
    }
    return targets.empty() ? 0.0 : std::exp(-0.5 * sum / double(targets.size()));
  };
}

}  // namespace

GestureSet msrc12Gestures() {
  using namespace skeleton;
  GestureSet set;
  set.name = "MSRC-12";
  set.models.push_back(
      model("rest", 0,
            {length(kLeftHandAboveShoulder, -0.55, 0.15), length(kRightHandAboveShoulder, -0.55, 0.15),
             length(kLeftHandForward, 0.08, 0.15), length(kRightHandForward, 0.08, 0.15)},
            false));
  set.models.push_back(
      model("G1 lift outstretched arms", 1,
            {length(kLeftHandAboveHead, 0.25, 0.12), length(kRightHandAboveHead, 0.25, 0.12),
             length(kLeftHandHeadDistance, 0.5, 0.15), length(kRightHandHeadDistance, 0.5, 0.15)}));
  set.models.push_back(
      model("G4 goggles", 4,
            {length(kLeftHandHeadDistance, 0.19, 0.06), length(kRightHandHeadDistance, 0.19, 0.06),
             length(kLeftHandAboveHead, -0.08, 0.07), length(kRightHandAboveHead, -0.08, 0.07)}));
  // The action point of a shot is the recoil: the joined hands kick up to
  // about 0.25 m above the shoulders. Aiming (hands joined at shoulder
  // height, held for seconds by some people) is not the key pose, so a held
  // aim does not fire and every shot does.
  set.models.push_back(
      model("G6 shoot", 6,
            {length(kHandDistance, 0.05, 0.08), length(kLeftHandForward, 0.45, 0.15),
             length(kRightHandForward, 0.45, 0.15), length(kLeftHandAboveShoulder, 0.25, 0.12),
             length(kRightHandAboveShoulder, 0.25, 0.12)}));
  // A throw is fast and holds its key pose for a few frames only: it is
  // predicted to close on the key pose twice as fast, fires at a lower
  // level and without dwell time.
  GestureModel g8 = model("G8 throw", 8,
                          {length(kRightHandForward, 0.5, 0.12), length(kRightHandAboveShoulder, 0.22, 0.15),
                           length(kRightHandOut, 0.27, 0.12), length(kLeftHandAboveShoulder, -0.5, 0.2)});
  setGain(g8, 0.5);
  g8.onLevel = 0.45;
  g8.dwellFrames = 0;
  set.models.push_back(g8);
  set.models.push_back(
      model("G9 had enough", 9,
            {length(kLeftHandHeadDistance, 0.15, 0.06), length(kRightHandHeadDistance, 0.15, 0.06),
             length(kLeftHandAboveHead, 0.07, 0.07), length(kRightHandAboveHead, 0.07, 0.07)}));
  set.models.push_back(
      model("reach across", 0,
            {length(kRightHandOppositeShoulderDistance, 0.28, 0.08),
             length(kRightHandAboveShoulder, 0.15, 0.12), length(kLeftHandHeadDistance, 0.7, 0.2)},
            false));
  set.decision.onLevel = 0.55;
  set.decision.offLevel = 0.3;
  set.decision.dwellFrames = 2;
  set.decision.refractory = 0.5;  // 15 frames at 30 Hz
  GestureModel g10 =
      model("G10 change weapon", 10,
            {length(kRightHandAboveShoulder, -0.3, 0.12),
             length(kRightHandOppositeShoulderDistance, 0.5, 0.12), length(kLeftHandForward, 0.35, 0.15)});
  g10.after = "reach across";
  set.models.push_back(g10);
  return set;
}

GestureSet precogStrikes() {
  using namespace skeleton;
  GestureSet set;
  set.name = "PRECOG";
  set.models.push_back(
      model("rest", 0,
            {length(kLeftHandAboveShoulder, -0.33, 0.12), length(kRightHandAboveShoulder, -0.33, 0.12),
             length(kLeftHandForward, 0.15, 0.12), length(kRightHandForward, 0.15, 0.12)},
            false));
  set.models.push_back(
      model("right punch", 1,
            {length(kRightHandForward, 0.56, 0.12), length(kRightHandAboveShoulder, 0.2, 0.2),
             length(kRightHandOut, 0.15, 0.15), angle(kRightElbow, 2.8, 0.6)}));
  set.models.push_back(model("left punch", 2,
                             {length(kLeftHandForward, 0.54, 0.12), length(kLeftHandAboveShoulder, 0.22, 0.2),
                              length(kLeftHandOut, 0.12, 0.15), angle(kLeftElbow, 2.8, 0.6)}));
  set.models.push_back(model("back fist", 7,
                             {length(kRightHandOut, 0.55, 0.15), length(kRightHandAboveShoulder, 0.15, 0.15),
                              length(kRightHandForward, 0.13, 0.2)}));
  set.models.push_back(
      model("elbow strike", 8,
            {length(kRightHandForward, 0.43, 0.1), length(kRightHandOppositeShoulderDistance, 0.3, 0.1),
             length(kRightHandAboveShoulder, 0.12, 0.1), angle(kRightElbow, 1.2, 0.4)}));
  // Strikes are fast: predicted to close on their key pose at 40 % of the
  // remaining distance per frame.
  for (std::size_t i = 1; i < set.models.size(); ++i) setGain(set.models[i], 0.4);
  set.decision.onLevel = 0.5;
  set.decision.offLevel = 0.3;
  set.decision.refractory = 0.5;  // 15 frames at 30 Hz
  return set;
}

std::string gestureName(const GestureSet& set, int gesture) {
  for (const GestureModel& g : set.models) {
    if (g.reported && g.gesture == gesture) return g.name;
  }
  return (set.name == "MSRC-12" ? "G" : "label ") + std::to_string(gesture);
}

std::vector<int> reportedGestures(const GestureSet& set) {
  std::vector<int> r;
  for (const GestureModel& g : set.models) {
    if (g.reported && std::find(r.begin(), r.end(), g.gesture) == r.end()) r.push_back(g.gesture);
  }
  return r;
}

Recogniser::Recogniser(const GestureSet& set, std::size_t threads) : set_(set) {
  CoreOptions options;
  options.threads = threads;
  core_ = Core::make(options);

  std::set<std::string> known(skeleton::bodyFeatureAspects().begin(), skeleton::bodyFeatureAspects().end());
  known.insert(skeleton::armAngleAspects().begin(), skeleton::armAngleAspects().end());
  for (std::size_t i = 0; i < set_.models.size(); ++i) {
    const GestureModel& g = set_.models[i];
    StringVector subscriptions{skeleton::kTrunkLength};
    for (const AspectTarget& t : g.targets) {
      if (known.count(t.aspect) == 0) {
        throw UsageError("gesture model '" + g.name + "' uses unknown aspect '" + t.aspect + "'");
      }
      if (!(t.tolerance > 0) || !(t.gain > 0) || t.gain > 1) {
        throw UsageError("gesture model '" + g.name + "': aspect '" + t.aspect +
                         "' needs tolerance > 0 and 0 < gain <= 1");
      }
      if (std::find(subscriptions.begin(), subscriptions.end(), t.aspect) == subscriptions.end()) {
        subscriptions.push_back(t.aspect);
      }
    }
    PairOptions pair;
    pair.confidence = poseConfidence(g);
    // The leak is the Core's decay rule (c <- leak c + gain): hammer-eval only reads.
    pair.decay = set_.decision.leak;
    core_->registerPair(boost::make_shared<PoseInverse>(g, subscriptions, set_.decision.leak),
                        SimpleForwardModel::make(g.name + " body", followCommand), pair);
    if (!g.reported && g.gesture == 0 && restIndex_ < 0) restIndex_ = int(i);
  }
  evidence_.assign(set_.models.size(), 0.0);
  const std::vector<int> gestures = reportedGestures(set_);
  for (const GestureModel& g : set_.models) {
    slot_.push_back(std::size_t(std::find(gestures.begin(), gestures.end(), g.gesture) - gestures.begin()));
  }
  armed_.assign(gestures.size(), true);
  lastEvent_.assign(gestures.size(), 0.0);
  fired_.assign(gestures.size(), false);
  above_.assign(set_.models.size(), 0);
}

Recogniser::~Recogniser() = default;

bool Recogniser::step(const skeleton::Skeleton& frame) {
  newEvents_.clear();
  const std::size_t lag = std::max<std::size_t>(1, set_.velocityFrames);
  const skeleton::Skeleton* previous = nullptr;
  if (!history_.empty())
    previous = history_.size() >= lag ? &history_[history_.size() - lag] : &history_.front();
  State::Ptr state;
  try {
    state = skeleton::bodyState(frame, previous);
  } catch (const skeleton::MissingJointError&) {
    ++skipped_;
    return false;
  }
  history_.push_back(frame);
  if (history_.size() > lag) history_.erase(history_.begin());

  core_->step(state);
  core_->confidences(confidences_);
  const DecisionOptions& d = set_.decision;
  // Pairs were registered in model order, so index i is model i.
  for (std::size_t i = 0; i < set_.models.size(); ++i) evidence_[i] = confidences_[i] * (1.0 - d.leak);

  const double rest = restIndex_ >= 0 ? evidence_[std::size_t(restIndex_)] : 0.0;
  // A gesture re-arms when every pair reporting it is below the re-arming
  // level: variants of one gesture share one decision, so that an instance
  // fires once whichever variant sees it.
  std::vector<bool> low(armed_.size(), true);
  for (std::size_t i = 0; i < set_.models.size(); ++i) {
    if (set_.models[i].reported && evidence_[i] >= d.offLevel) low[slot_[i]] = false;
  }
  for (std::size_t k = 0; k < armed_.size(); ++k) {
    if (low[k]) armed_[k] = true;
  }
  int best = -1;
  for (std::size_t i = 0; i < set_.models.size(); ++i) {
    if (!set_.models[i].reported) continue;
    const GestureModel& g = set_.models[i];
    above_[i] = evidence_[i] >= (g.onLevel >= 0 ? g.onLevel : d.onLevel) ? above_[i] + 1 : 0;
    if (best < 0 || evidence_[i] > evidence_[std::size_t(best)]) best = int(i);
  }
  active_ = false;
  if (best >= 0) {
    const std::size_t b = std::size_t(best);
    const double e = evidence_[b];
    active_ = e >= d.offLevel && e > rest;
    const std::size_t k = slot_[b];
    // The 1e-9 s absorbs the rounding of n × period: 15 frames at 30 Hz are 0.5 s.
    const bool refractory = fired_[k] && frame.time - lastEvent_[k] < d.refractory - 1e-9;
    const double on = set_.models[b].onLevel >= 0 ? set_.models[b].onLevel : d.onLevel;
    const std::size_t dwell =
        set_.models[b].dwellFrames >= 0 ? std::size_t(set_.models[b].dwellFrames) : d.dwellFrames;
    if (e >= on && above_[b] > dwell && armed_[k] && e >= rest + d.restMargin && !refractory) {
      newEvents_.push_back({used_, frame.time, set_.models[b].gesture, e});
      armed_[k] = false;
      fired_[k] = true;
      lastEvent_[k] = frame.time;
    }
  }
  ++used_;
  return true;
}

RecordingTrace recognise(skeleton::SkeletonReader& reader, const GestureSet& set, std::size_t threads) {
  Recogniser recogniser(set, threads);
  RecordingTrace trace;
  skeleton::Skeleton frame;
  while (reader.next(frame)) {
    if (!recogniser.step(frame)) continue;
    trace.times.push_back(frame.time);
    trace.labels.push_back(frame.label);
    trace.evidence.push_back(recogniser.evidence());
    trace.active.push_back(recogniser.active());
    for (const Event& e : recogniser.newEvents()) trace.events.push_back(e);
  }
  trace.skippedByReader = reader.skippedFrames();
  trace.skippedByRecogniser = recogniser.framesSkipped();
  return trace;
}

}  // namespace eval
}  // namespace HAMMER
