#include <hammer/train/choice.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <regex>
#include <set>

#include <hammer/errors.hpp>
#include <hammer/train/boosting.hpp>

namespace HAMMER {
namespace train {

namespace fs = std::filesystem;

std::vector<LearnedDecision> decisionGrid(LearnedMode mode) {
  std::vector<LearnedDecision> grid;
  if (mode == LearnedMode::Probabilistic) {
    for (double temperature : {0.01, 0.02, 0.05, 0.1, 0.2}) {
      for (double on : {0.5, 0.6, 0.7, 0.8, 0.9, 0.95}) {
        LearnedDecision d;
        d.temperature = temperature;
        d.on = on;
        d.off = on - 0.3;
        grid.push_back(d);
      }
    }
  } else {
    for (double on : {0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8}) {
      LearnedDecision d;
      d.on = on;
      d.off = on - 0.2;
      grid.push_back(d);
    }
  }
  return grid;
}

std::vector<double> detectorLevels() {
  return {0.1, 0.15, 0.2, 0.3, 0.4, 0.5, 0.7, 0.8, 0.9, 0.95, 0.98, 0.99, 0.995, 0.998};
}

double detectorRearmLevel(double on) { return on - std::min(kDetectorRearm, on / 2.0); }

std::vector<double> detectorBudgets() { return {0.1, 0.3, std::numeric_limits<double>::infinity()}; }

std::string subjectOf(const std::string& path) {
  std::string stem = fs::path(path).stem().string();
  static const std::regex msrc(".*_p([0-9]+)$"), precog("^Seq[0-9]+_([0-9]+)$");
  std::smatch m;
  if (std::regex_match(stem, m, msrc)) return "p" + m[1].str();
  if (std::regex_match(stem, m, precog)) return "person " + m[1].str();
  return stem;
}

std::vector<int> scoredLabelsOf(const std::vector<learned::GestureSpec>& specs) {
  std::vector<int> r;
  for (const learned::GestureSpec& s : specs) {
    if (s.reported) r.push_back(s.label);
  }
  return r;
}

namespace {

struct Loaded {
  const learned::Demonstration* demo = nullptr;
  std::string subject;
  std::vector<TruthItem> truth;
  double seconds = 0;
};

// One trace of a demonstration under the models that did not see its subject.
struct Replay {
  const Loaded* recording;
  LearnedTrace trace;
};

// Index of the best grid point: highest macro-F1, then fewest false
// positives, then the earlier point (the grid's order is fixed a priori).
std::size_t bestOf(const std::vector<Evaluation>& scored) {
  std::size_t best = 0;
  for (std::size_t i = 1; i < scored.size(); ++i) {
    const double a = scored[i].macroF1(), b = scored[best].macroF1();
    if (a > b + 1e-12 ||
        (std::abs(a - b) <= 1e-12 && scored[i].falsePositives() < scored[best].falsePositives())) {
      best = i;
    }
  }
  return best;
}

// The detector over the pairs learns from the inner folds' traces (each
// training subject's recordings run by models that did not see that
// subject, as a new person's would be). Both kinds are learned:
// - linear: the statistics of every frame labelled as a gesture's action
//   point or as none;
// - boosted: every frame labelled as a gesture's action point, and one
//   "none" frame in kNoneStride, weighted kNoneStride so that the classes
//   keep their proportions.
// The firing levels of each kind are scored by kDetectorGroups-fold
// cross-validation over those subjects (fit on the other groups, score the
// held-out group); then the kind and the false-positive budget
// (detectorBudgets()) with the best inner macro-F1 are kept (ties to the
// boosted kind, then to the tighter budget), and that kind is fitted on
// every training subject.
constexpr std::size_t kNoneStride = 10;
constexpr std::size_t kDetectorGroups = 3;

void addBoostRows(const learned::Demonstration& demo, const std::vector<std::vector<double>>& inputs,
                  const learned::ModelSet& models, const LearnedTrace& trace, BoostData& data) {
  const std::vector<int> classes = detectorClasses(demo, models, &trace);
  std::size_t none = 0;
  for (std::size_t f = 0; f < inputs.size(); ++f) {
    if (classes[f] > 0) data.add(inputs[f], std::size_t(classes[f]), 1.0);
    if (classes[f] == 0 && none++ % kNoneStride == 0) data.add(inputs[f], 0, double(kNoneStride));
  }
}

// The training rows of one kind, in groups of subjects.
struct DetectorRows {
  learned::DetectorKind kind;
  std::size_t dims;
  std::vector<BoostData> boosted;
  std::vector<learned::DetectorStats> linear;

  DetectorRows(learned::DetectorKind k, std::size_t groups, std::size_t classes, std::size_t d)
      : kind(k), dims(d) {
    if (k == learned::DetectorKind::Boosted)
      boosted.assign(groups, BoostData(d));
    else
      linear.assign(groups, learned::DetectorStats(classes, d));
  }
  void add(std::size_t group, const Replay& r, const std::vector<std::vector<double>>& inputs,
           const learned::ModelSet& models) {
    if (kind == learned::DetectorKind::Boosted)
      addBoostRows(*r.recording->demo, inputs, models, r.trace, boosted[group]);
    else
      addDetectorStats(*r.recording->demo, inputs, models, linear[group], &r.trace);
  }
  // The detector fitted on every group but @p left (every group if @p left is out of range).
  learned::Detector fitWithout(std::size_t left, std::size_t classes) const {
    if (kind == learned::DetectorKind::Boosted) {
      BoostData rows(dims);
      for (std::size_t g = 0; g < boosted.size(); ++g) {
        if (g != left) rows.merge(boosted[g]);
      }
      return fitBoosted(rows, classes);
    }
    learned::DetectorStats stats(classes, dims);
    for (std::size_t g = 0; g < linear.size(); ++g) {
      if (g != left) stats.merge(linear[g]);
    }
    learned::Detector d = learned::fitDetector(stats);
    d.on.assign(classes, 1.0);
    d.off.assign(classes, 1.0);
    d.posteriorFires.assign(classes, false);
    return d;
  }
};

double ratePerMinute(std::size_t count, double seconds) {
  return seconds > 0 ? double(count) / (seconds / 60.0) : 0.0;
}

// Per gesture: the best F1 among the levels whose false positives stay
// within @p budget a minute on the inner folds (ties to fewer false
// positives, then to the lower level); if none does, the level with the
// fewest false positives.
std::size_t levelWithin(const std::vector<Evaluation>& scored, int g, double budget) {
  std::size_t best = scored.size();
  for (std::size_t l = 0; l < scored.size(); ++l) {
    if (ratePerMinute(scored[l].score(g).falsePositives, scored[l].seconds()) > budget) continue;
    if (best == scored.size()) {
      best = l;
      continue;
    }
    const GestureScore a = scored[l].score(g), b = scored[best].score(g);
    if (a.f1 > b.f1 + 1e-12 || (std::abs(a.f1 - b.f1) <= 1e-12 && a.falsePositives < b.falsePositives))
      best = l;
  }
  if (best < scored.size()) return best;
  best = 0;
  for (std::size_t l = 1; l < scored.size(); ++l) {
    if (scored[l].score(g).falsePositives < scored[best].score(g).falsePositives) best = l;
  }
  return best;
}

// The per-gesture choice of one kind under one budget, and its inner macro-F1.
struct DetectorChoice {
  learned::DetectorKind kind = learned::DetectorKind::Boosted;
  double budget = 0;
  std::vector<std::size_t> level;  // per gesture of @p gestures: index into detectorLevels()
  std::vector<bool> byPosterior;
  double f1 = 0;
};

// Per gesture, its level (levelWithin), then the trigger that did better
// on the training people: the detector's, or the probabilistic mode's if
// its F1 is higher and its false positives within the same budget (ties
// to the detector).
DetectorChoice chooseLevels(const std::vector<Evaluation>& scored, const std::vector<int>& gestures,
                            const Evaluation& probabilistic, learned::DetectorKind kind, double budget) {
  DetectorChoice c;
  c.kind = kind;
  c.budget = budget;
  for (int g : gestures) {
    const std::size_t best = levelWithin(scored, g, budget);
    const double byDetector = scored[best].score(g).f1, byPosterior = probabilistic.score(g).f1;
    const bool posteriorWithin =
        ratePerMinute(probabilistic.score(g).falsePositives, probabilistic.seconds()) <= budget;
    const bool usePosterior = byPosterior > byDetector && posteriorWithin;
    c.level.push_back(best);
    c.byPosterior.push_back(usePosterior);
    c.f1 += (usePosterior ? byPosterior : byDetector) / double(gestures.size());
  }
  return c;
}

void chooseDetector(const std::vector<std::vector<Replay>>& replays,
                    const std::vector<learned::ModelSet>& models, const std::vector<int>& gestures,
                    const Evaluation& probabilistic, learned::Detector& detector, double& bestF1,
                    double& budget) {
  const std::size_t classes = models.front().gestures.size() + 1;
  const std::size_t groups = std::min(kDetectorGroups, replays.size());
  const std::vector<double> levels = detectorLevels();
  DetectorChoice chosen;
  bool first = true;
  // The rows of both kinds are kept until both are scored: only the kind
  // kept is fitted on every training subject (a boosted fit is the
  // costliest step of the choice).
  std::vector<DetectorRows> kept;
  kept.reserve(2);
  // Boosted first: ties go to it.
  for (learned::DetectorKind kind : {learned::DetectorKind::Boosted, learned::DetectorKind::Linear}) {
    const std::size_t dims = learned::DetectorInput::sizeFor(models.front().features.size(), classes, kind);
    kept.emplace_back(kind, groups, classes, dims);
    DetectorRows& rows = kept.back();
    for (std::size_t f = 0; f < replays.size(); ++f) {
      for (const Replay& r : replays[f])
        rows.add(f % groups, r, detectorInputs(*r.recording->demo, r.trace, models[f], kind), models[f]);
    }
    std::vector<Evaluation> scored(levels.size(), Evaluation(gestures));
    for (std::size_t g = 0; g < groups; ++g) {
      learned::Detector d = rows.fitWithout(g, classes);
      for (std::size_t f = g; f < replays.size(); f += groups) {
        for (const Replay& r : replays[f]) {
          const std::vector<std::vector<double>> p =
              detectorPosteriors(detectorInputs(*r.recording->demo, r.trace, models[f], kind), d);
          for (std::size_t l = 0; l < levels.size(); ++l) {
            d.on.assign(classes, levels[l]);
            d.off.assign(classes, detectorRearmLevel(levels[l]));
            scored[l].add(r.recording->truth, detectorEvents(r.trace, p, models[f], d), kTightTolerance,
                          r.recording->seconds);
          }
        }
      }
    }
    for (double b : detectorBudgets()) {
      const DetectorChoice c = chooseLevels(scored, gestures, probabilistic, kind, b);
      if (first || c.f1 > chosen.f1 + 1e-12) {
        chosen = c;
        first = false;
      }
    }
  }
  for (const DetectorRows& rows : kept) {
    if (rows.kind == chosen.kind) detector = rows.fitWithout(groups, classes);
  }
  const learned::ModelSet& shape = models.front();
  for (std::size_t i = 0; i < gestures.size(); ++i) {
    for (std::size_t k = 0; k < shape.gestures.size(); ++k) {
      if (shape.gestures[k].label != gestures[i]) continue;
      detector.on[k + 1] = levels[chosen.level[i]];
      detector.off[k + 1] = detectorRearmLevel(levels[chosen.level[i]]);
      detector.posteriorFires[k + 1] = chosen.byPosterior[i];
    }
  }
  bestF1 = chosen.f1;
  budget = chosen.budget;
}

// Inner leave-one-subject-out over @p training (pointers into the loaded set).
void innerChoice(const std::vector<const Loaded*>& training, const std::vector<learned::GestureSpec>& specs,
                 const learned::TrainOptions& options, LearnedDecision& additive,
                 LearnedDecision& probabilistic, double& additiveF1, double& probabilisticF1,
                 learned::Detector& detector, double& detectorF1, double& detectorBudget,
                 const ProgressFunction& progress = ProgressFunction()) {
  std::set<std::string> subjects;
  for (const Loaded* l : training) subjects.insert(l->subject);
  if (subjects.size() < 2) {
    throw UsageError("inner cross-validation needs recordings of at least two subjects");
  }
  // The models of the inner folds differ, but the decision layer only reads
  // their traces; it is scored with the models of the fold the trace came from.
  std::vector<std::vector<Replay>> replays;
  std::vector<learned::ModelSet> models;
  for (const std::string& held : subjects) {
    std::vector<const learned::Demonstration*> learnOn;
    for (const Loaded* l : training) {
      if (l->subject != held) learnOn.push_back(l->demo);
    }
    models.push_back(learned::train(learnOn, specs, options));
    replays.emplace_back();
    for (const Loaded* l : training) {
      if (l->subject == held) replays.back().push_back({l, runLearned(*l->demo, models.back())});
    }
    if (progress) progress("inner fold", models.size(), subjects.size(), held);
  }
  const std::vector<int> gestures = scoredLabelsOf(specs);
  Evaluation bestProbabilistic(gestures);
  for (LearnedMode mode : {LearnedMode::Additive, LearnedMode::Probabilistic}) {
    const std::vector<LearnedDecision> grid = decisionGrid(mode);
    std::vector<Evaluation> scored(grid.size(), Evaluation(gestures));
    // The posterior depends on the temperature and switch probability only:
    // computed once per such pair of values, then every level is tried on it.
    std::vector<std::vector<double>> scores;
    for (std::size_t f = 0; f < replays.size(); ++f) {
      for (const Replay& r : replays[f]) {
        for (std::size_t g = 0; g < grid.size(); ++g) {
          const bool same = g > 0 && grid[g].temperature == grid[g - 1].temperature &&
                            grid[g].switchProbability == grid[g - 1].switchProbability;
          if (!same) learnedScores(r.trace, mode, grid[g], scores);
          scored[g].add(r.recording->truth, triggerEvents(r.trace, scores, models[f], grid[g], mode),
                        kTightTolerance, r.recording->seconds);
        }
      }
    }
    const std::size_t best = bestOf(scored);
    (mode == LearnedMode::Additive ? additive : probabilistic) = grid[best];
    (mode == LearnedMode::Additive ? additiveF1 : probabilisticF1) = scored[best].macroF1();
    if (mode == LearnedMode::Probabilistic) bestProbabilistic = scored[best];
  }
  chooseDetector(replays, models, gestures, bestProbabilistic, detector, detectorF1, detectorBudget);
}

}  // namespace

void chooseDecision(const std::vector<const learned::Demonstration*>& demonstrations,
                    const std::vector<learned::GestureSpec>& gestures, const learned::TrainOptions& options,
                    const std::vector<int>& scoredLabels, LearnedDecision& additive,
                    LearnedDecision& probabilistic, double* additiveF1, double* probabilisticF1,
                    learned::Detector* detectorOut, double* detectorF1, const ProgressFunction& progress,
                    double* detectorBudget) {
  std::vector<Loaded> loaded;
  for (const learned::Demonstration* d : demonstrations) {
    Loaded l;
    l.demo = d;
    l.subject = subjectOf(d->path);
    l.truth = truthOf(*d, scoredLabels);
    std::vector<double> times;
    for (const skeleton::Skeleton& f : d->frames) times.push_back(f.time);
    l.seconds = durationOf(times);
    loaded.push_back(std::move(l));
  }
  std::vector<const Loaded*> training;
  training.reserve(loaded.size());
  for (const Loaded& l : loaded) training.push_back(&l);
  double a = 0, p = 0, dF1 = 0, budget = 0;
  learned::Detector detector;
  innerChoice(training, gestures, options, additive, probabilistic, a, p, detector, dF1, budget, progress);
  if (additiveF1) *additiveF1 = a;
  if (probabilisticF1) *probabilisticF1 = p;
  if (detectorOut) *detectorOut = detector;
  if (detectorF1) *detectorF1 = dF1;
  if (detectorBudget) *detectorBudget = budget;
}

}  // namespace train
}  // namespace HAMMER
