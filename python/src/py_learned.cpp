// hammer.learned: model files, the gesture recogniser frame by frame, and
// learning from recordings or from numpy arrays (the library hammer-train
// and hammer-live run).

#include <pybind11/stl.h>

#include <sstream>

#include <hammer/learned/model_file.hpp>
#include <hammer/learned/recogniser.hpp>
#include <hammer/learned/training.hpp>
#include <hammer/train/learn.hpp>
#include <hammer/train/recordings.hpp>

#include "recording.hpp"
#include "util/format.hpp"

namespace HAMMER {
namespace python {

namespace {

using namespace learned;

py::array_t<double> arrayOf(const std::vector<double>& v) {
  py::array_t<double> a(py::ssize_t(v.size()));
  std::copy(v.begin(), v.end(), a.mutable_data());
  return a;
}

// The label numbers of a Recording's labels: ints as they are, CSV texts
// through @p labels (as loadDemonstration numbers them).
std::vector<int> frameLabelsOf(const py::object& values, std::size_t frames, CsvLabels& labels) {
  std::vector<int> out;
  const py::array a = py::array::ensure(values);
  if (a && (a.dtype().kind() == 'i' || a.dtype().kind() == 'u')) {
    out = py::cast<std::vector<int>>(py::list(a));
  } else {
    for (const py::handle& v : py::list(values)) {
      if (py::isinstance<py::int_>(v)) {
        out.push_back(v.cast<int>());
        continue;
      }
      const std::string text = py::str(v);
      out.push_back(isNullLabel(text) ? 0 : labels.numberOf(text));
    }
  }
  if (out.size() != frames)
    throw UsageError("labels must have one entry per frame (" + std::to_string(frames) + "), not " +
                     std::to_string(out.size()));
  return out;
}

Demonstration demonstrationOf(std::vector<skeleton::Skeleton> frames, const py::object& labels,
                              const py::object& actionPoints, const TrainOptions& options,
                              const std::string& name, CsvLabels* csvLabels) {
  if (!actionPoints.is_none()) {
    std::vector<skeleton::Tag> tags;
    for (const py::handle& point : actionPoints) {
      if (py::isinstance<skeleton::Tag>(point)) {
        tags.push_back(point.cast<skeleton::Tag>());
        continue;
      }
      // (time in seconds, gesture label)
      const py::tuple t = py::tuple(py::reinterpret_borrow<py::object>(point));
      if (t.size() != 2) throw UsageError("an action point is a Tag or a (time, label) pair");
      skeleton::Tag tag{};
      tag.timeUs = std::int64_t(std::llround(t[0].cast<double>() * 1e6));
      tag.gesture = t[1].cast<int>();
      tags.push_back(tag);
    }
    py::gil_scoped_release release;
    return makeDemonstration(std::move(frames), tags, options, name);
  }
  if (labels.is_none()) throw UsageError(name + ": no labels (give labels or actionPoints)");
  CsvLabels local;
  const std::vector<int> numbers = frameLabelsOf(labels, frames.size(), csvLabels ? *csvLabels : local);
  py::gil_scoped_release release;
  return makeDemonstration(std::move(frames), numbers, options, name);
}

// hammer-train's labels from Python: texts, or label numbers.
std::vector<std::string> labelTextsOf(const py::object& values) {
  std::vector<std::string> out;
  if (values.is_none()) return out;
  if (py::isinstance<py::str>(values)) throw UsageError("labels: a list of labels, not one text");
  for (const py::handle& v : values) out.push_back(py::str(v));
  return out;
}

// hammer-train over Python's inputs: paths (files or folders, as on its
// command line) or Demonstrations, not a mixture.
ModelSet trainAsProgram(const py::list& inputs, const py::object& labels, const py::object& distractors,
                        bool tune, bool detector, bool onset, CsvLabels* csvLabels,
                        train::LearnReport* report, const py::object& progress) {
  train::LearnOptions options;
  options.labels = labelTextsOf(labels);
  options.distractors = labelTextsOf(distractors);
  options.tune = tune;
  options.detector = detector;
  options.onset = onset;
  std::vector<const Demonstration*> pointers;
  std::vector<std::string> paths;
  for (const py::handle& item : inputs) {
    if (py::isinstance<Demonstration>(item)) {
      pointers.push_back(item.cast<const Demonstration*>());
    } else if (py::isinstance<py::str>(item) || py::hasattr(item, "__fspath__")) {
      paths.push_back(py::str(py::module_::import("os").attr("fspath")(item)));
    } else {
      throw UsageError("train: an input is a path (file or folder) or a Demonstration, not a " +
                       std::string(py::str(py::type::of(item).attr("__name__"))));
    }
  }
  if (!pointers.empty() && !paths.empty())
    throw UsageError("train: give either paths or Demonstrations, not both");
  train::LearnReport local;
  train::LearnReport& said = report != nullptr ? *report : local;
  CsvLabels ownLabels;
  CsvLabels& numbering = csvLabels != nullptr ? *csvLabels : ownLabels;
  train::ProgressFunction told;
  if (!progress.is_none()) {
    told = [progress](const std::string& what, std::size_t done, std::size_t total,
                      const std::string& subject) {
      py::gil_scoped_acquire acquire;
      progress(what, done, total, subject);
    };
  }
  std::vector<Demonstration> loaded;
  py::gil_scoped_release release;
  if (!paths.empty()) {
    std::vector<train::SkippedFile> skipped;
    const std::vector<std::string> files = train::listRecordings(paths, skipped);
    for (const train::SkippedFile& f : skipped) said.warnings.push_back(f.path + ": " + f.reason);
    loaded = train::loadDemonstrations(files, options, numbering);
    for (const Demonstration& d : loaded) pointers.push_back(&d);
  }
  const std::vector<GestureSpec> gestures = train::gesturesOf(pointers, numbering, options, &said);
  return train::learnModels(pointers, gestures, options, &said, told);
}

const char* triggerName(const GestureDetection& d) { return d.byDetector ? "detector" : "posterior"; }

}  // namespace

void defineLearned(py::module_& parent) {
  py::module_ m = parent.def_submodule(
      "learned",
      "Gesture pairs learned from demonstrations (hammer-train's model files), recognised frame by frame "
      "(what hammer-live --models runs), and learned from recordings or numpy arrays.");
  m.attr("__name__") = "hammer.learned";
  m.attr("kModelFileVersion") = kModelFileVersion;

  py::enum_<ConfidenceMode>(m, "ConfidenceMode", "What a learned pair adds to its confidence each step.")
      .value("Additive", ConfidenceMode::Additive, "a similarity in (0, 1]")
      .value("Probabilistic", ConfidenceMode::Probabilistic,
             "the log-likelihood of the frame under the pair's prediction (default)");
  py::enum_<FeatureKind>(m, "FeatureKind", "How a feature is normalised for body size.")
      .value("Length", FeatureKind::Length)
      .value("Velocity", FeatureKind::Velocity)
      .value("Angle", FeatureKind::Angle);
  py::class_<Feature>(m, "Feature", "One feature: an aspect of the body State and its normalisation.")
      .def(py::init([](std::string aspect, FeatureKind kind) {
             return Feature{std::move(aspect), kind};
           }),
           "aspect"_a, "kind"_a = FeatureKind::Length)
      .def_readwrite("aspect", &Feature::aspect)
      .def_readwrite("kind", &Feature::kind)
      .def("__repr__",
           [](const Feature& f) { return "Feature('" + f.aspect + "', " + featureKindName(f.kind) + ")"; });
  m.def("defaultFeatures", &defaultFeatures, "The features hammer-train uses unless told otherwise.");

  py::class_<Gaussian>(m, "Gaussian", "A diagonal Gaussian over the feature vector.")
      .def(py::init<>())
      .def_readwrite("mean", &Gaussian::mean)
      .def_readwrite("variance", &Gaussian::variance);
  py::class_<GestureTemplate>(m, "GestureTemplate",
                              "A gesture: a left-to-right chain of phase states over the approach to its "
                              "action point. Attributes are copies: assign a whole list to change one.")
      .def(py::init<>())
      .def_readwrite("name", &GestureTemplate::name)
      .def_readwrite("label", &GestureTemplate::label)
      .def_readwrite("actionPhase", &GestureTemplate::actionPhase)
      .def_readwrite("durationFrames", &GestureTemplate::durationFrames)
      .def_readwrite("instances", &GestureTemplate::instances)
      .def_readwrite("stay", &GestureTemplate::stay)
      .def_readwrite("next", &GestureTemplate::next)
      .def_readwrite("skip", &GestureTemplate::skip)
      .def_readwrite("restart", &GestureTemplate::restart)
      .def_readwrite("reported", &GestureTemplate::reported)
      .def_readwrite("states", &GestureTemplate::states);
  py::class_<NullModel>(m, "NullModel", "The resting/null pair: a mixture of diagonal Gaussians.")
      .def(py::init<>())
      .def_readwrite("name", &NullModel::name)
      .def_readwrite("frames", &NullModel::frames)
      .def_readwrite("weights", &NullModel::weights)
      .def_readwrite("components", &NullModel::components);
  py::class_<DecisionParameters>(m, "DecisionParameters", "Parameters of the two confidence modes.")
      .def(py::init<>())
      .def_readwrite("switchProbability", &DecisionParameters::switchProbability)
      .def_readwrite("temperature", &DecisionParameters::temperature)
      .def_readwrite("posteriorOn", &DecisionParameters::posteriorOn)
      .def_readwrite("posteriorOff", &DecisionParameters::posteriorOff)
      .def_readwrite("leak", &DecisionParameters::leak)
      .def_readwrite("additiveOn", &DecisionParameters::additiveOn)
      .def_readwrite("additiveOff", &DecisionParameters::additiveOff)
      .def_readwrite("refractoryFrames", &DecisionParameters::refractoryFrames);
  py::class_<Detector>(m, "Detector", "The action-point detector of a model file (empty: none).")
      .def(py::init<>())
      .def_readonly("classes", &Detector::classes)
      .def_readonly("dims", &Detector::dims)
      .def_readonly("on", &Detector::on)
      .def_readonly("off", &Detector::off)
      .def_readonly("refractoryFrames", &Detector::refractoryFrames)
      .def("empty", &Detector::empty)
      .def("firesByPosterior", &Detector::firesByPosterior, "cls"_a,
           "True if class cls fires through the probabilistic mode's trigger.");

  py::class_<ModelSet>(m, "ModelSet", "Everything hammer-train learned: the contents of a model file.")
      .def(py::init<>())
      .def_readwrite("version", &ModelSet::version)
      .def_readwrite("comments", &ModelSet::comments)
      .def_readwrite("framePeriod", &ModelSet::framePeriod)
      .def_readwrite("velocityFrames", &ModelSet::velocityFrames)
      .def_readwrite("features", &ModelSet::features)
      .def_readwrite("decision", &ModelSet::decision)
      .def_readwrite("null", &ModelSet::null)
      .def_readwrite("gestures", &ModelSet::gestures)
      .def_readwrite("detector", &ModelSet::detector)
      .def(
          "toString",
          [](const ModelSet& models) {
            std::ostringstream out;
            writeModelSet(out, models);
            return out.str();
          },
          "The model file's text.")
      .def("__repr__", [](const ModelSet& models) {
        return "<hammer.learned.ModelSet: " + std::to_string(models.gestures.size()) + " gestures" +
               (models.detector.empty() ? "" : " and a detector") + ">";
      });
  m.def("readModelSet", static_cast<ModelSet (*)(const std::string&)>(&readModelSet), "path"_a,
        py::call_guard<py::gil_scoped_release>(),
        "Reads a model file. Raises ParseError naming the file, line and column of what is wrong.");
  m.def(
      "parseModelSet",
      [](const std::string& text, const std::string& name) {
        std::istringstream in(text);
        return readModelSet(in, name);
      },
      "text"_a, "name"_a = "<string>", "Reads a model file's text; name is used in error messages.");
  m.def("writeModelSet", static_cast<void (*)(const std::string&, const ModelSet&)>(&writeModelSet), "path"_a,
        "models"_a, py::call_guard<py::gil_scoped_release>(),
        "Writes a model file (as hammer-train does). Raises Error if it cannot be written.");
  m.def("validate", &validate, "models"_a, "Raises UsageError naming the model and the field that is wrong.");

  // Learning.
  py::class_<TrainOptions>(m, "TrainOptions", "Settings of learning; every default is hammer-train's.")
      .def(py::init<>())
      .def_readwrite("features", &TrainOptions::features)
      .def_readwrite("velocityFrames", &TrainOptions::velocityFrames)
      .def_readwrite("framePeriod", &TrainOptions::framePeriod)
      .def_readwrite("detectOnset", &TrainOptions::detectOnset, "hammer-train --onset")
      .def_readwrite("approachSeconds", &TrainOptions::approachSeconds)
      .def_readwrite("maxApproachSeconds", &TrainOptions::maxApproachSeconds)
      .def_readwrite("onsetFraction", &TrainOptions::onsetFraction)
      .def_readwrite("beforeOnsetSeconds", &TrainOptions::beforeOnsetSeconds)
      .def_readwrite("afterSeconds", &TrainOptions::afterSeconds)
      .def_readwrite("framesPerState", &TrainOptions::framesPerState)
      .def_readwrite("minStates", &TrainOptions::minStates)
      .def_readwrite("maxStates", &TrainOptions::maxStates)
      .def_readwrite("nullComponents", &TrainOptions::nullComponents)
      .def_readwrite("varianceFloor", &TrainOptions::varianceFloor)
      .def_readwrite("restart", &TrainOptions::restart)
      .def_readwrite("decision", &TrainOptions::decision);
  py::class_<GestureSpec>(m, "GestureSpec",
                          "A gesture to learn: its label, name and whether it fires events.")
      .def(py::init([](int label, std::string name, bool reported) {
             return GestureSpec{label, std::move(name), reported};
           }),
           "label"_a, "name"_a, "reported"_a = true)
      .def_readwrite("label", &GestureSpec::label)
      .def_readwrite("name", &GestureSpec::name)
      .def_readwrite("reported", &GestureSpec::reported, "False: a distractor that competes but never fires.")
      .def("__repr__", [](const GestureSpec& s) {
        return "GestureSpec(" + std::to_string(s.label) + ", '" + s.name + "'" +
               (s.reported ? "" : ", False") + ")";
      });
  py::class_<Instance>(m, "Instance", "One labelled gesture instance; frame indices into the demonstration.")
      .def_readonly("label", &Instance::label)
      .def_readonly("first", &Instance::first)
      .def_readonly("action", &Instance::action)
      .def_readonly("last", &Instance::last);
  py::enum_<DemonstrationFormat>(m, "DemonstrationFormat")
      .value("Msrc12", DemonstrationFormat::Msrc12)
      .value("Precog", DemonstrationFormat::Precog)
      .value("Csv", DemonstrationFormat::Csv);
  py::class_<CsvLabels>(m, "CsvLabels",
                        "The numbers of CSV label texts, shared across the files of one training (as "
                        "hammer-train shares them).")
      .def(py::init<>())
      .def_readwrite("numbers", &CsvLabels::numbers)
      .def("numberOf", &CsvLabels::numberOf, "text"_a)
      .def("nameOf", &CsvLabels::nameOf, "number"_a);
  m.def("isNullLabel", &isNullLabel, "text"_a, "True for label texts meaning 'no gesture'.");
  py::class_<Demonstration>(m, "Demonstration",
                            "A recording ready for learning: frames, features, instances.")
      .def_readonly("path", &Demonstration::path)
      .def_readonly("format", &Demonstration::format)
      .def_property_readonly(
          "features",
          [](const Demonstration& d) {
            const std::size_t dims = d.features.empty() ? 0 : d.features.front().size();
            py::array_t<double> a({py::ssize_t(d.features.size()), py::ssize_t(dims)});
            double* out = a.mutable_data();
            for (const std::vector<double>& x : d.features) out = std::copy(x.begin(), x.end(), out);
            return a;
          },
          "Feature vector of each frame kept (frames x features).")
      .def_readonly("frameLabels", &Demonstration::frameLabels)
      .def_readonly("instances", &Demonstration::instances)
      .def_readonly("skippedFrames", &Demonstration::skippedFrames)
      .def("__len__", [](const Demonstration& d) { return d.frames.size(); });
  m.def(
      "loadDemonstration",
      [](const std::string& path, const TrainOptions& options, CsvLabels* labels) {
        CsvLabels local;
        py::gil_scoped_release release;
        return loadDemonstration(path, options, labels != nullptr ? *labels : local);
      },
      "path"_a, "options"_a = TrainOptions(), "labels"_a = nullptr,
      "Reads a labelled recording (MSRC-12 with its .tagstream, PRECOG, or CSV with a 'label' column). Give "
      "one CsvLabels to every call of a training so that CSV labels are numbered alike.");
  m.def(
      "makeDemonstration",
      [](const Recording& recording, const py::object& labels, const py::object& actionPoints,
         const TrainOptions& options, CsvLabels* csvLabels) {
        py::object l = labels.is_none() ? recording.labels : labels;
        py::object a = actionPoints;
        if (l.is_none() && a.is_none() && !recording.tags.empty()) a = py::cast(recording.tags);
        return demonstrationOf(framesOf(recording), l, a, options,
                               recording.path.empty() ? "frames" : recording.path, csvLabels);
      },
      "recording"_a, "labels"_a = py::none(), "actionPoints"_a = py::none(), "options"_a = TrainOptions(),
      "csvLabels"_a = nullptr,
      "A demonstration from a Recording: labelled per frame (labels, default the recording's) or by action "
      "points (MSRC-12 Tags or (time, label) pairs; default the recording's tags).");
  m.def(
      "makeDemonstration",
      [](const py::object& positions, const py::object& times, const py::object& labels,
         const py::object& actionPoints, const py::object& tracked, const TrainOptions& options,
         const std::string& name, CsvLabels* csvLabels) {
        return demonstrationOf(framesFromArrays(positions, times, tracked, py::none()), labels, actionPoints,
                               options, name, csvLabels);
      },
      "positions"_a, "times"_a, "labels"_a = py::none(), "actionPoints"_a = py::none(),
      "tracked"_a = py::none(), "options"_a = TrainOptions(), "name"_a = "frames", "csvLabels"_a = nullptr,
      "A demonstration from numpy arrays: positions (frames x joints x 3), times (s), and either per-frame "
      "labels (0 or a null text: no gesture; each run of one label is an instance) or action points. name "
      "stands for the file name: train() finds the person in it, as hammer-train does in a path.");
  m.def(
      "train",
      [](const std::vector<const Demonstration*>& demonstrations, const std::vector<GestureSpec>& gestures,
         const TrainOptions& options) {
        py::gil_scoped_release release;
        return learned::train(demonstrations, gestures, options);
      },
      "demonstrations"_a, "gestures"_a, "options"_a = TrainOptions(),
      "Learns one pair per gesture (in that order) and the null pair, as hammer-train --no-detector does. "
      "Raises UsageError if a gesture has no instance or no frame is free of gestures.");
  py::class_<train::LearnReport>(
      m, "LearnReport", "What train() said as it went: hammer-train's stdout notes and stderr warnings.")
      .def(py::init<>())
      .def_readonly("notes", &train::LearnReport::notes)
      .def_readonly("warnings", &train::LearnReport::warnings);
  m.def(
      "train", &trainAsProgram, "inputs"_a, py::kw_only(), "labels"_a = py::none(),
      "distractors"_a = py::none(), "tune"_a = false, "detector"_a = true, "onset"_a = false,
      "csvLabels"_a = nullptr, "report"_a = nullptr, "progress"_a = py::none(),
      "hammer-train from Python: learns from recordings (paths of files or folders, as on its command line) "
      "or Demonstrations (a person per distinct name: MSRC-12 '_p<NN>', PRECOG 'SeqX_Y', else the name), "
      "with its options (labels, distractors, tune, detector=False for --no-detector, onset). Returns the "
      "model set hammer-train writes for the same recordings and options, byte for byte (writeModelSet), "
      "the action-point detector included when they show two or more people. progress(what, done, total, "
      "subject) is told of each inner fold. Raises UsageError on an unknown label or one asked for twice, "
      "Error if the inputs are not of one format.");
  m.def(
      "instanceCounts",
      [](const std::vector<const Demonstration*>& demonstrations) { return instanceCounts(demonstrations); },
      "demonstrations"_a, "The labels with instances, and how many each has.");

  // Recognition.
  py::class_<GestureDetection>(m, "GestureDetection", "A gesture the recogniser recognised at a frame.")
      .def_readonly("gesture", &GestureDetection::gesture, "Index into ModelSet.gestures.")
      .def_readonly("time", &GestureDetection::time, "Timestamp (s) of the frame at which it fired.")
      .def_readonly("score", &GestureDetection::score,
                    "Its confidence: posterior, additive evidence, or the detector's smoothed peak.")
      .def_readonly("byDetector", &GestureDetection::byDetector)
      .def_property_readonly("trigger", &triggerName, "'detector' or 'posterior' (as hammer-live's events).")
      .def_readonly("progress", &GestureDetection::progress, "The gesture pair's progress then.")
      .def_readonly("leadingSince", &GestureDetection::leadingSince,
                    "Timestamp of the first frame of the run in which it led every pair.")
      .def("__repr__", [](const GestureDetection& d) {
        return "GestureDetection(gesture=" + std::to_string(d.gesture) +
               ", time=" + format::fixed(d.time, 6) + ", score=" + format::fixed(d.score, 6) +
               ", trigger=" + triggerName(d) + ")";
      });
  py::class_<GestureRecogniser>(m, "GestureRecogniser",
                                "The learned gestures of one person, frame by frame, with the model file's "
                                "decision parameters: a recording replayed through it gives exactly "
                                "hammer-live's and hammer-eval --models' events. One thread at a time.")
      .def(py::init<const ModelSet&, ConfidenceMode>(), "models"_a, "mode"_a = ConfidenceMode::Probabilistic)
      .def("step", &GestureRecogniser::step, "frame"_a, py::call_guard<py::gil_scoped_release>(),
           "One frame, in timestamp order; True if a gesture fired (see detections()). Raises "
           "MissingJointError, changing nothing, if a joint the features need is not tracked.")
      .def("detection", &GestureRecogniser::detection, "The first detection of the last frame.")
      .def("detections", &GestureRecogniser::detections, "Every detection of the last frame (a list).")
      .def("usesDetector", &GestureRecogniser::usesDetector)
      .def(
          "scores", [](const GestureRecogniser& r) { return arrayOf(r.scores()); },
          "Every pair's score after the last frame (null first).")
      .def(
          "progress", [](const GestureRecogniser& r) { return arrayOf(r.progress()); },
          "Every pair's progress after the last frame.")
      .def("leader", &GestureRecogniser::leader, "The pair leading the scores (0: the null pair).")
      .def("names", &GestureRecogniser::names, "Pair names: the null pair, then the gestures.")
      .def("models", &GestureRecogniser::models)
      .def("mode", &GestureRecogniser::mode)
      .def("frames", &GestureRecogniser::frames, "Frames used so far.");
}

}  // namespace python
}  // namespace HAMMER
