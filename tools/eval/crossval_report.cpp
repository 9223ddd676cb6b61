// Text and JSON reports of hammer-eval --cross-validate subject.
#include <algorithm>
#include <cmath>
#include <ostream>

#include <hammer/version.hpp>

#include "crossval.hpp"
#include "util/format.hpp"

namespace HAMMER {
namespace eval {

namespace {

using namespace format;

struct Spread {
  double min = 0, max = 0, sd = 0, mean = 0;
  std::string worst;
};

Spread spreadOf(const CrossValidation& cv, const Scores SubjectResult::*which) {
  Spread s;
  if (cv.subjects.empty()) return s;
  s.min = 2;
  s.max = -1;
  for (const SubjectResult& r : cv.subjects) {
    const double f = (r.*which).tight.macroF1();
    s.mean += f;
    if (f < s.min) {
      s.min = f;
      s.worst = r.subject;
    }
    s.max = std::max(s.max, f);
  }
  s.mean /= double(cv.subjects.size());
  for (const SubjectResult& r : cv.subjects) {
    const double d = (r.*which).tight.macroF1() - s.mean;
    s.sd += d * d;
  }
  s.sd = std::sqrt(s.sd / double(cv.subjects.size()));
  return s;
}

std::string median(const std::vector<double>& v) { return v.empty() ? "-" : fixed(percentile(v, 50), 0); }

std::vector<const Evaluation*> unitsOf(const CrossValidation& cv, const Scores SubjectResult::*which,
                                       bool tight) {
  std::vector<const Evaluation*> u;
  for (const SubjectResult& r : cv.subjects) u.push_back(tight ? &(r.*which).tight : &(r.*which).loose);
  return u;
}

double macroF1Of(const Evaluation& e) { return e.macroF1(); }
double falsePositivesPerMinuteOf(const Evaluation& e) { return e.falsePositivesPerMinute(); }

// "[lo, hi]": the 95 % bootstrap interval over the held-out subjects.
std::string interval(const Interval& i, int decimals) {
  return "[" + fixed(i.lo, decimals) + ", " + fixed(i.hi, decimals) + "]";
}

constexpr int kRecognisers = 4;
// The hand-built pairs were tuned by hand on MSRC-12 subjects p05, p11 and
// p28 and on every PRECOG person (evaluation.md): their figures are partly
// in-sample, and the label says so wherever they are printed.
const char* const kModes[] = {"hand-built (partly in-sample)", "learned, additive", "learned, probabilistic",
                              "learned + detector"};
const Scores SubjectResult::*const kSubjectScores[] = {&SubjectResult::baseline, &SubjectResult::additive,
                                                       &SubjectResult::probabilistic,
                                                       &SubjectResult::detector};
const Scores CrossValidation::*const kPooledScores[] = {
    &CrossValidation::baseline, &CrossValidation::additive, &CrossValidation::probabilistic,
    &CrossValidation::detector};

// Per gesture class of the detector: its firing level, or P when it fires by the posterior.
std::string detectorChoice(const SubjectResult& r) {
  std::string s;
  for (std::size_t c = 1; c < r.detectorOn.size(); ++c) {
    const bool p = c < r.detectorByPosterior.size() && r.detectorByPosterior[c];
    // A class that never fires (a distractor) keeps the level 1 and shows as '-'.
    s += (c > 1 ? " " : "") + (p                        ? std::string("P")
                               : r.detectorOn[c] >= 1.0 ? "-"
                                                        : fixed(r.detectorOn[c], 3));
  }
  return s;
}

const char* detectorKindName(learned::DetectorKind kind) {
  return kind == learned::DetectorKind::Boosted ? "boosted" : "linear";
}

// The inner false-positive budget a fold chose ("none" for no constraint).
std::string budgetText(double budget) { return std::isinf(budget) ? "none" : fixed(budget, 1); }

std::string gestureLabel(const CrossValidation& cv, int g) {
  for (const learned::GestureSpec& s : cv.learnedGestures) {
    if (s.label == g) return s.name;
  }
  return std::to_string(g);
}

void writeSet(std::ostream& out, const CrossValidation& cv, const std::string& title,
              const std::string& unit) {
  std::size_t recordings = 0, frames = 0;
  for (const SubjectResult& r : cv.subjects) {
    recordings += r.recordings;
    frames += r.frames;
  }
  out << "\n== " << title << ", leave-one-" << unit << "-out: " << cv.subjects.size() << " " << unit << "s, "
      << recordings << " recordings, " << frames << " frames, " << cv.probabilistic.tight.items()
      << " ground-truth items\n"
      << "each fold learns the pairs on the other " << unit
      << "s only and chooses the decision parameters by an inner leave-one-" << unit << "-out over them\n\n";
  out << "[lo, hi]: 95 % bootstrap interval over the held-out " << unit << "s (" << kBootstrapResamples
      << " resamples)\n";
  out << pad("pooled over held-out " + unit + "s", 34) << lpad("F1 333ms", 9) << lpad("[95 %]", 15)
      << lpad("F1 1s", 7) << lpad("[95 %]", 15) << lpad("FP/min", 8) << lpad("[95 %]", 14)
      << lpad("lat med", 8) << lpad("p90", 6) << "   worst " << unit << "      spread (min..max, sd)\n";
  for (int m = 0; m < kRecognisers; ++m) {
    const Scores& s = cv.*kPooledScores[m];
    const Spread sp = spreadOf(cv, kSubjectScores[m]);
    out << pad(kModes[m], 34) << lpad(fixed(s.tight.macroF1(), 3), 9)
        << lpad(interval(bootstrapInterval(unitsOf(cv, kSubjectScores[m], true), macroF1Of), 3), 15)
        << lpad(fixed(s.loose.macroF1(), 3), 7)
        << lpad(interval(bootstrapInterval(unitsOf(cv, kSubjectScores[m], false), macroF1Of), 3), 15)
        << lpad(fixed(s.tight.falsePositivesPerMinute(), 2), 8)
        << lpad(interval(bootstrapInterval(unitsOf(cv, kSubjectScores[m], true), falsePositivesPerMinuteOf),
                         2),
                14)
        << lpad(median(s.tight.latenciesMs()), 8)
        << lpad(s.tight.latenciesMs().empty() ? "-" : fixed(percentile(s.tight.latenciesMs(), 90), 0), 6)
        << "   " << pad(sp.worst + " " + fixed(sp.min, 3), 18) << fixed(sp.min, 2) << ".." << fixed(sp.max, 2)
        << ", sd " << fixed(sp.sd, 3) << "\n";
  }
  out << "\nper gesture, pooled, +-333 ms: F1 (precision/recall), median latency ms; learned + detector: "
         "F1 [95 %]\n";
  out << pad("gesture", 30) << lpad("items", 6) << "   " << pad("baseline", 22) << pad("learned additive", 22)
      << pad("learned probabilistic", 22) << pad("learned + detector", 22) << "F1 [95 %]\n";
  for (int g : cv.probabilistic.tight.gestures()) {
    out << pad(gestureLabel(cv, g), 30) << lpad(std::to_string(cv.probabilistic.tight.score(g).items), 6)
        << "   ";
    for (int m = 0; m < kRecognisers; ++m) {
      const Evaluation& e = (cv.*kPooledScores[m]).tight;
      const GestureScore sc = e.score(g);
      out << pad(fixed(sc.f1, 2) + " (" + fixed(sc.precision, 2) + "/" + fixed(sc.recall, 2) + ") " +
                     median(e.latenciesMs(g)),
                 22);
    }
    out << fixed(cv.detector.tight.score(g).f1, 2) << " "
        << interval(bootstrapInterval(unitsOf(cv, &SubjectResult::detector, true),
                                      [g](const Evaluation& e) { return e.score(g).f1; }),
                    2)
        << "\n";
  }
  out << "\nper held-out " << unit
      << ": macro-F1 at +-333 ms, false positives per minute, chosen parameters\n";
  out << pad(unit, 12) << lpad("rec", 4) << lpad("baseline", 10) << lpad("additive", 10)
      << lpad("probab.", 10) << lpad("detector", 10) << lpad("FP/min b/a/p/d", 22)
      << "   additive on | probabilistic T, on | detector kind, inner FP budget per gesture and minute: "
         "per gesture its level, or P (by the posterior)   (inner F1 a/p/d)\n";
  for (const SubjectResult& r : cv.subjects) {
    out << pad(r.subject, 12) << lpad(std::to_string(r.recordings), 4);
    for (int m = 0; m < kRecognisers; ++m) out << lpad(fixed((r.*kSubjectScores[m]).tight.macroF1(), 3), 10);
    out << lpad(fixed(r.baseline.tight.falsePositivesPerMinute(), 1) + "/" +
                    fixed(r.additive.tight.falsePositivesPerMinute(), 1) + "/" +
                    fixed(r.probabilistic.tight.falsePositivesPerMinute(), 1) + "/" +
                    fixed(r.detector.tight.falsePositivesPerMinute(), 1),
                22)
        << "   " << fixed(r.additiveChoice.on, 2) << " | " << fixed(r.probabilisticChoice.temperature, 2)
        << ", " << fixed(r.probabilisticChoice.on, 2) << " | " << detectorKindName(r.detectorKind) << " "
        << budgetText(r.detectorBudget) << ": " << detectorChoice(r) << "   (" << fixed(r.innerAdditiveF1, 3)
        << "/" << fixed(r.innerProbabilisticF1, 3) << "/" << fixed(r.innerDetectorF1, 3) << ")\n";
  }
  out << "\nanticipation (learned, probabilistic): does the right pair lead the posterior at the action "
         "point, "
         "and since how long without a break\n";
  out << pad("gesture", 30) << lpad("items", 6) << lpad("led", 7) << lpad("lead med ms", 13) << lpad("p25", 7)
      << lpad("p75", 7) << lpad("progress at action point (median)", 35) << "\n";
  for (const auto& kv : cv.anticipation) {
    const Anticipation& a = kv.second;
    if (a.instances == 0) continue;
    out << pad(gestureLabel(cv, kv.first), 30) << lpad(std::to_string(a.instances), 6)
        << lpad(fixed(a.instances ? 100.0 * double(a.ledAtAction) / double(a.instances) : 0.0, 0) + "%", 7)
        << lpad(median(a.leadMs), 13) << lpad(a.leadMs.empty() ? "-" : fixed(percentile(a.leadMs, 25), 0), 7)
        << lpad(a.leadMs.empty() ? "-" : fixed(percentile(a.leadMs, 75), 0), 7)
        << lpad(a.progressAtAction.empty() ? "-" : fixed(percentile(a.progressAtAction, 50), 2), 35) << "\n";
  }
  out << "\nanticipation events (as hammer-live emits them: the gesture leads the posterior and its progress "
         "passes 0.5): instances announced within "
      << fixed(kAnnouncementWindow, 0)
      << " s before their action point, lead before it, error of the lead the template predicts, "
         "announcements "
         "followed by no instance\n";
  out << pad("gesture", 30) << lpad("items", 6) << lpad("announced", 11) << lpad("lead med ms", 13)
      << lpad("p25", 7) << lpad("p75", 7) << lpad("predicted-measured med ms", 27) << lpad("false", 7)
      << "\n";
  for (const auto& kv : cv.anticipation) {
    const Anticipation& a = kv.second;
    if (a.instances == 0) continue;
    out << pad(gestureLabel(cv, kv.first), 30) << lpad(std::to_string(a.instances), 6)
        << lpad(fixed(100.0 * double(a.announced) / double(a.instances), 0) + "%", 11)
        << lpad(median(a.announcedLeadMs), 13)
        << lpad(a.announcedLeadMs.empty() ? "-" : fixed(percentile(a.announcedLeadMs, 25), 0), 7)
        << lpad(a.announcedLeadMs.empty() ? "-" : fixed(percentile(a.announcedLeadMs, 75), 0), 7)
        << lpad(median(a.predictedLeadErrorMs), 27) << lpad(std::to_string(a.falseAnnouncements), 7) << "\n";
  }
}

// The detector's choice per gesture class: its firing level, or null when it
// fires by the posterior or never (a distractor).
std::string jsonLevels(const SubjectResult& r) {
  std::string s = "[";
  for (std::size_t c = 1; c < r.detectorOn.size(); ++c) {
    const bool p = c < r.detectorByPosterior.size() && r.detectorByPosterior[c];
    s += (c > 1 ? ", " : "") + (p || r.detectorOn[c] >= 1.0 ? std::string("null") : num(r.detectorOn[c]));
  }
  return s + "]";
}

void jsonScores(std::ostream& out, const Evaluation& e, const CrossValidation& cv) {
  out << "{\"macro_f1\": " << num(e.macroF1()) << ", \"macro_precision\": " << num(e.macroPrecision())
      << ", \"macro_recall\": " << num(e.macroRecall()) << ", \"items\": " << e.items()
      << ", \"true_positives\": " << e.truePositives() << ", \"false_positives\": " << e.falsePositives()
      << ", \"false_positives_per_minute\": " << num(e.falsePositivesPerMinute())
      << ", \"latency_ms_median\": "
      << (e.latenciesMs().empty() ? "null" : num(percentile(e.latenciesMs(), 50))) << ", \"gestures\": [";
  bool first = true;
  for (int g : e.gestures()) {
    const GestureScore s = e.score(g);
    out << (first ? "" : ", ") << "{\"gesture\": " << g << ", \"name\": " << jsonString(gestureLabel(cv, g))
        << ", \"items\": " << s.items << ", \"precision\": " << num(s.precision)
        << ", \"recall\": " << num(s.recall) << ", \"f1\": " << num(s.f1) << "}";
    first = false;
  }
  out << "]}";
}

const char* const kJsonNames[] = {"baseline", "additive", "probabilistic", "detector"};

std::string jsonInterval(const Interval& i) { return "[" + num(i.lo) + ", " + num(i.hi) + "]"; }

// With @p pooled, the 95 % bootstrap intervals over the subjects beside the pooled figures.
void jsonModes(std::ostream& out, const Scores* const (&all)[kRecognisers], const CrossValidation& cv,
               const std::string& indent, bool pooled = false) {
  const char* const* names = kJsonNames;
  out << "{";
  for (int m = 0; m < kRecognisers; ++m) {
    out << (m ? "," : "") << "\n" << indent << "  \"" << names[m] << "\": {\"tight\": ";
    jsonScores(out, all[m]->tight, cv);
    out << ", \"loose\": ";
    jsonScores(out, all[m]->loose, cv);
    if (pooled) {
      out << ", \"interval95\": {\"macro_f1_tight\": "
          << jsonInterval(bootstrapInterval(unitsOf(cv, kSubjectScores[m], true), macroF1Of))
          << ", \"macro_f1_loose\": "
          << jsonInterval(bootstrapInterval(unitsOf(cv, kSubjectScores[m], false), macroF1Of))
          << ", \"false_positives_per_minute_tight\": "
          << jsonInterval(bootstrapInterval(unitsOf(cv, kSubjectScores[m], true), falsePositivesPerMinuteOf))
          << ", \"f1_tight_per_gesture\": {";
      bool first = true;
      for (int g : all[m]->tight.gestures()) {
        out << (first ? "" : ", ") << "\"" << g << "\": "
            << jsonInterval(bootstrapInterval(unitsOf(cv, kSubjectScores[m], true),
                                              [g](const Evaluation& e) { return e.score(g).f1; }));
        first = false;
      }
      out << "}}";
    }
    out << "}";
  }
  out << "\n" << indent << "}";
}

void jsonSet(std::ostream& out, const CrossValidation& cv) {
  out << "{\n    \"folds\": " << cv.subjects.size() << ",\n    \"pooled\": ";
  jsonModes(out, {&cv.baseline, &cv.additive, &cv.probabilistic, &cv.detector}, cv, "    ", true);
  out << ",\n    \"spread\": {";
  const char* const* names = kJsonNames;
  for (int m = 0; m < kRecognisers; ++m) {
    const Spread s = spreadOf(cv, kSubjectScores[m]);
    out << (m ? ", " : "") << "\"" << names[m] << "\": {\"worst_subject\": " << jsonString(s.worst)
        << ", \"min\": " << num(s.min) << ", \"max\": " << num(s.max) << ", \"mean\": " << num(s.mean)
        << ", \"sd\": " << num(s.sd) << "}";
  }
  out << "},\n    \"subjects\": [";
  for (std::size_t i = 0; i < cv.subjects.size(); ++i) {
    const SubjectResult& r = cv.subjects[i];
    out << (i ? "," : "") << "\n      {\"subject\": " << jsonString(r.subject)
        << ", \"recordings\": " << r.recordings << ", \"frames\": " << r.frames
        << ", \"additive_on\": " << num(r.additiveChoice.on)
        << ", \"probabilistic_temperature\": " << num(r.probabilisticChoice.temperature)
        << ", \"probabilistic_on\": " << num(r.probabilisticChoice.on) << ", \"detector_kind\": \""
        << detectorKindName(r.detectorKind) << "\", \"detector_budget\": "
        << (std::isinf(r.detectorBudget) ? std::string("null") : num(r.detectorBudget))
        << ", \"detector_levels\": " << jsonLevels(r) << ", \"inner_f1_additive\": " << num(r.innerAdditiveF1)
        << ", \"inner_f1_probabilistic\": " << num(r.innerProbabilisticF1)
        << ", \"inner_f1_detector\": " << num(r.innerDetectorF1) << ",\n       \"scores\": ";
    jsonModes(out, {&r.baseline, &r.additive, &r.probabilistic, &r.detector}, cv, "       ");
    out << "}";
  }
  out << "\n    ],\n    \"anticipation\": [";
  bool first = true;
  for (const auto& kv : cv.anticipation) {
    const Anticipation& a = kv.second;
    out << (first ? "" : ",") << "\n      {\"gesture\": " << kv.first
        << ", \"name\": " << jsonString(gestureLabel(cv, kv.first)) << ", \"instances\": " << a.instances
        << ", \"led_at_action_point\": " << a.ledAtAction
        << ", \"lead_ms_median\": " << (a.leadMs.empty() ? "null" : num(percentile(a.leadMs, 50)))
        << ", \"progress_at_action_point_median\": "
        << (a.progressAtAction.empty() ? "null" : num(percentile(a.progressAtAction, 50))) << "}";
    first = false;
  }
  out << "\n    ]\n  }";
}

}  // namespace

void writeCrossValidationText(std::ostream& out, const CrossValidationRun& run) {
  out << "hammer-eval " << HAMMER_VERSION_MAJOR << "." << HAMMER_VERSION_MINOR << "." << HAMMER_VERSION_PATCH
      << ", cross-validation by subject\n";
  if (!run.msrc12.empty()) writeSet(out, run.msrc12, "MSRC-12, the 12-gesture task", "subject");
  if (!run.msrc12Arm.empty())
    writeSet(out, run.msrc12Arm, "MSRC-12, the 6 arm gestures with the other six as distractors", "subject");
  if (!run.precog.empty())
    writeSet(out, run.precog, "PRECOG 2016 (arm strikes; kicks learned as distractors)", "person");
  if (run.msrc12.empty() && run.precog.empty()) out << "\nno recording could be evaluated\n";
  out << "\nskipped files: " << run.skipped.size() << "\n";
  for (const SkippedFile& s : run.skipped) out << "  " << s.path << ": " << s.reason << "\n";
}

void writeCrossValidationJson(std::ostream& out, const CrossValidationRun& run) {
  out << "{\n  \"tool\": \"hammer-eval\",\n  \"version\": \"" << HAMMER_VERSION_MAJOR << "."
      << HAMMER_VERSION_MINOR << "." << HAMMER_VERSION_PATCH
      << "\",\n  \"cross_validation\": \"subject\",\n  \"msrc12\": ";
  if (run.msrc12.empty())
    out << "null";
  else
    jsonSet(out, run.msrc12);
  out << ",\n  \"msrc12_arm\": ";
  if (run.msrc12Arm.empty())
    out << "null";
  else
    jsonSet(out, run.msrc12Arm);
  out << ",\n  \"precog\": ";
  if (run.precog.empty())
    out << "null";
  else
    jsonSet(out, run.precog);
  out << ",\n  \"skipped\": [";
  for (std::size_t i = 0; i < run.skipped.size(); ++i) {
    out << (i ? "," : "") << "\n    {\"path\": " << jsonString(run.skipped[i].path)
        << ", \"reason\": " << jsonString(run.skipped[i].reason) << "}";
  }
  out << "\n  ]\n}\n";
}

}  // namespace eval
}  // namespace HAMMER
