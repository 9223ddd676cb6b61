#include <hammer/learned/model_file.hpp>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <istream>
#include <locale>
#include <ostream>
#include <sstream>

#include <hammer/skeleton/angles.hpp>
#include <hammer/skeleton/features.hpp>
#include <hammer/skeleton/readers.hpp>

namespace HAMMER {
namespace learned {

const std::vector<Feature>& defaultFeatures() {
  using namespace skeleton;
  static const std::vector<Feature> features = {{kLeftHandForward, FeatureKind::Length},
                                                {kLeftHandAboveShoulder, FeatureKind::Length},
                                                {kLeftHandOut, FeatureKind::Length},
                                                {kRightHandForward, FeatureKind::Length},
                                                {kRightHandAboveShoulder, FeatureKind::Length},
                                                {kRightHandOut, FeatureKind::Length},
                                                {kLeftHandAboveHead, FeatureKind::Length},
                                                {kRightHandAboveHead, FeatureKind::Length},
                                                {kHandDistance, FeatureKind::Length},
                                                {kLeftHandOppositeShoulderDistance, FeatureKind::Length},
                                                {kRightHandOppositeShoulderDistance, FeatureKind::Length},
                                                {kLeftHandForwardVelocity, FeatureKind::Velocity},
                                                {kLeftHandUpVelocity, FeatureKind::Velocity},
                                                {kLeftHandOutVelocity, FeatureKind::Velocity},
                                                {kRightHandForwardVelocity, FeatureKind::Velocity},
                                                {kRightHandUpVelocity, FeatureKind::Velocity},
                                                {kRightHandOutVelocity, FeatureKind::Velocity},
                                                {kLeftElbow, FeatureKind::Angle},
                                                {kRightElbow, FeatureKind::Angle},
                                                {kHipHeight, FeatureKind::Length},
                                                {kHeadHeight, FeatureKind::Length},
                                                {kTrunkPitch, FeatureKind::Angle},
                                                {kLeftKnee, FeatureKind::Angle},
                                                {kRightKnee, FeatureKind::Angle},
                                                {kLeftKneeForward, FeatureKind::Length},
                                                {kRightKneeForward, FeatureKind::Length},
                                                {kLeftAnkleForward, FeatureKind::Length},
                                                {kRightAnkleForward, FeatureKind::Length},
                                                {kLeftAnkleAboveHip, FeatureKind::Length},
                                                {kRightAnkleAboveHip, FeatureKind::Length}};
  return features;
}

skeleton::WholeBody wholeBodyOf(const std::vector<Feature>& features) {
  const StringVector& whole = skeleton::wholeBodyFeatureAspects();
  for (const Feature& f : features) {
    if (std::find(whole.begin(), whole.end(), f.aspect) != whole.end()) return skeleton::WholeBody::Required;
  }
  return skeleton::WholeBody::IfTracked;
}

const char* featureKindName(FeatureKind kind) {
  switch (kind) {
    case FeatureKind::Length:
      return "length";
    case FeatureKind::Velocity:
      return "velocity";
    case FeatureKind::Angle:
      return "angle";
  }
  return "length";
}

namespace {

void checkGaussian(const Gaussian& g, std::size_t dims, const std::string& what) {
  if (g.mean.size() != dims || g.variance.size() != dims) {
    throw UsageError(what + ": " + std::to_string(g.mean.size()) + " means and " +
                     std::to_string(g.variance.size()) + " variances for " + std::to_string(dims) +
                     " features");
  }
  for (std::size_t d = 0; d < dims; ++d) {
    if (!std::isfinite(g.mean[d]) || !std::isfinite(g.variance[d]) || !(g.variance[d] > 0)) {
      throw UsageError(what + ": feature " + std::to_string(d) + " needs a finite mean and a variance > 0");
    }
  }
}

bool probability(double p) { return std::isfinite(p) && p >= 0 && p <= 1; }

}  // namespace

void validate(const ModelSet& m) {
  const std::size_t dims = m.features.size();
  if (dims == 0) throw UsageError("model set: no feature");
  if (!(m.framePeriod > 0) || !std::isfinite(m.framePeriod))
    throw UsageError("model set: frame_period must be > 0");
  if (m.velocityFrames == 0) throw UsageError("model set: velocity_frames must be >= 1");
  const DecisionParameters& d = m.decision;
  if (!probability(d.switchProbability) || !(d.temperature > 0) || !probability(d.posteriorOn) ||
      !probability(d.posteriorOff) || d.posteriorOff > d.posteriorOn || !probability(d.leak) || d.leak >= 1 ||
      !(d.additiveOff <= d.additiveOn)) {
    throw UsageError("model set: decision parameters out of range (see docs/learning.md)");
  }
  if (m.null.components.empty() || m.null.weights.size() != m.null.components.size()) {
    throw UsageError("null model '" + m.null.name + "': needs as many weights as components (>= 1)");
  }
  double sum = 0;
  for (std::size_t c = 0; c < m.null.components.size(); ++c) {
    if (!(m.null.weights[c] > 0) || !std::isfinite(m.null.weights[c])) {
      throw UsageError("null model '" + m.null.name + "': weights must be > 0");
    }
    sum += m.null.weights[c];
    checkGaussian(m.null.components[c], dims,
                  "null model '" + m.null.name + "' component " + std::to_string(c));
  }
  if (std::abs(sum - 1.0) > 1e-6) throw UsageError("null model '" + m.null.name + "': weights must sum to 1");
  if (m.gestures.empty()) throw UsageError("model set: no gesture");
  for (const GestureTemplate& g : m.gestures) {
    const std::string what = "gesture '" + g.name + "'";
    if (g.name.empty() || g.name.find_first_of("\"\n\r") != std::string::npos) {
      throw UsageError("model set: a gesture name must be non-empty, without quotes or line breaks");
    }
    if (g.name == m.null.name) throw UsageError(what + ": same name as the null model");
    if (g.states.size() < 2) throw UsageError(what + ": needs at least 2 states");
    if (!probability(g.actionPhase)) throw UsageError(what + ": action_phase must lie in [0, 1]");
    if (!probability(g.restart) || !probability(g.stay) || !probability(g.next) || !probability(g.skip) ||
        std::abs(g.stay + g.next + g.skip - 1.0) > 1e-6) {
      throw UsageError(what + ": transitions must be probabilities summing to 1");
    }
    for (std::size_t k = 0; k < g.states.size(); ++k)
      checkGaussian(g.states[k], dims, what + " state " + std::to_string(k));
    for (const GestureTemplate& o : m.gestures) {
      if (&o != &g && o.name == g.name) throw UsageError(what + ": two gestures with this name");
    }
  }
  if (!m.detector.empty()) {
    const Detector& det = m.detector;
    const std::size_t D = DetectorInput::sizeFor(dims, m.gestures.size() + 1, det.kind);
    const bool linear = det.kind == DetectorKind::Linear;
    if (det.classes != m.gestures.size() + 1 || det.dims != D ||
        (linear && (det.weights.size() != det.classes * D || det.bias.size() != det.classes))) {
      throw UsageError("detector: needs " + std::to_string(m.gestures.size() + 1) + " classes of " +
                       std::to_string(D) + " inputs");
    }
    if (!linear && det.trees.empty()) throw UsageError("detector: a boosted detector needs trees");
    for (std::size_t t = 0; t < det.trees.size(); ++t) {
      const BoostedTree& tree = det.trees[t];
      const std::size_t n = tree.feature.size();
      const std::string what = "detector tree " + std::to_string(t);
      if (n == 0 || tree.threshold.size() != n || tree.yes.size() != n || tree.no.size() != n ||
          tree.value.size() != n || tree.cls >= det.classes)
        throw UsageError(what + ": malformed (no node, arrays of different lengths or no such class)");
      for (std::size_t k = 0; k < n; ++k) {
        if (tree.feature[k] < 0) {
          if (!std::isfinite(tree.value[k])) throw UsageError(what + ": leaf values must be finite");
          continue;
        }
        // Children after their parent: walking a tree always ends at a leaf.
        if (std::size_t(tree.feature[k]) >= D || !std::isfinite(tree.threshold[k]) || tree.yes[k] <= int(k) ||
            tree.no[k] <= int(k) || std::size_t(tree.yes[k]) >= n || std::size_t(tree.no[k]) >= n)
          throw UsageError(what + " node " + std::to_string(k) + ": an input index below " +
                           std::to_string(D) +
                           ", a finite threshold and children later in the tree are needed");
      }
    }
    if (det.on.size() != det.classes || det.off.size() != det.classes)
      throw UsageError("detector: needs a firing and a re-arming level per class");
    for (std::size_t c = 0; c < det.classes; ++c) {
      if (!probability(det.on[c]) || !probability(det.off[c]) || det.off[c] > det.on[c])
        throw UsageError("detector: levels of class " + std::to_string(c) +
                         " out of range (0 <= off <= on <= 1)");
    }
    for (const std::vector<double>* v : {&det.weights, &det.bias}) {
      for (double x : *v) {
        if (!std::isfinite(x)) throw UsageError("detector: weights and biases must be finite");
      }
    }
  }
}

// ------------------------------------------------------------------ reading

namespace {

// Whether skeleton::bodyState() puts @p aspect into the States the pairs read.
bool isBodyStateAspect(const std::string& aspect) {
  for (const StringVector* names : {&skeleton::bodyFeatureAspects(), &skeleton::wholeBodyFeatureAspects(),
                                    &skeleton::armAngleAspects()}) {
    if (std::find(names->begin(), names->end(), aspect) != names->end()) return true;
  }
  return false;
}

// One line split into tokens, each with its 1-based column; "..." is one token.
struct Token {
  std::string text;
  std::size_t column;
};

class Reader {
 public:
  Reader(std::istream& in, const std::string& name) : in_(in), name_(name) {}

  // Next non-empty, non-comment line; false at the end. Comments are kept.
  bool nextLine() {
    std::string line;
    while (readLine(line)) {
      ++line_;
      if (!line.empty() && line.back() == '\r') line.pop_back();
      refuseControlCharacters(line);
      std::size_t i = 0;
      while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
      if (i == line.size()) continue;
      if (line[i] == '#') {
        commentBytes_ += line.size();
        if (commentBytes_ > skeleton::kMaxLineLength) {
          fail(1, "comments longer than " + std::to_string(skeleton::kMaxLineLength) + " bytes in all");
        }
        comments_.push_back(line.substr(std::min(line.size(), i + 2)));
        continue;
      }
      tokens_.clear();
      next_ = 0;
      while (i < line.size()) {
        if (line[i] == ' ' || line[i] == '\t') {
          ++i;
          continue;
        }
        const std::size_t start = i;
        if (line[i] == '"') {
          const std::size_t close = line.find('"', i + 1);
          if (close == std::string::npos) fail(start + 1, "unterminated quoted name");
          // A tab is a blank between words, but a control character in a name.
          const std::size_t tab = line.find('\t', i + 1);
          if (tab < close) fail(tab + 1, "control character \\x09 in a name");
          tokens_.push_back({line.substr(i + 1, close - i - 1), start + 1});
          i = close + 1;
        } else {
          while (i < line.size() && line[i] != ' ' && line[i] != '\t') {
            // The writer quotes names: a quote inside a word would not read back.
            if (line[i] == '"') fail(i + 1, "a quote inside a word (a name with a quote cannot be written)");
            ++i;
          }
          tokens_.push_back({line.substr(start, i - start), start + 1});
        }
      }
      return true;
    }
    return false;
  }

  [[noreturn]] void fail(std::size_t column, const std::string& message) const {
    throw ParseError(name_, line_, column, message);
  }
  std::size_t column() const { return next_ < tokens_.size() ? tokens_[next_].column : endColumn(); }
  std::size_t endColumn() const {
    return tokens_.empty() ? 1 : tokens_.back().column + tokens_.back().text.size();
  }

  const std::string& word(const char* what) {
    if (next_ >= tokens_.size()) fail(endColumn(), std::string("expected ") + what);
    return tokens_[next_++].text;
  }
  void keyword(const char* k) {
    const std::size_t c = column();
    if (word(k) != k) fail(c, std::string("expected '") + k + "'");
  }
  double number(const char* what) {
    const std::size_t c = column();
    const std::string& w = word(what);
    double v = 0;
    const auto r = std::from_chars(w.data(), w.data() + w.size(), v);
    if (r.ec != std::errc() || r.ptr != w.data() + w.size() || !std::isfinite(v)) {
      fail(c, std::string("expected ") + what + ", got '" + w + "'");
    }
    return v;
  }
  long integer(const char* what, long lo, long hi) {
    const std::size_t c = column();
    const std::string& w = word(what);
    long v = 0;
    const auto r = std::from_chars(w.data(), w.data() + w.size(), v);
    if (r.ec != std::errc() || r.ptr != w.data() + w.size() || v < lo || v > hi) {
      fail(c, std::string("expected ") + what + " (" + std::to_string(lo) + " to " + std::to_string(hi) +
                  "), got '" + w + "'");
    }
    return v;
  }
  void endOfLine() {
    if (next_ < tokens_.size()) fail(tokens_[next_].column, "unexpected '" + tokens_[next_].text + "'");
  }
  void needLine(const char* what) {
    if (!nextLine()) fail(0, std::string("unexpected end of file, expected ") + what);
  }
  const std::string& peek() const {
    static const std::string none;
    return next_ < tokens_.size() ? tokens_[next_].text : none;
  }
  std::vector<std::string>& comments() { return comments_; }
  std::size_t line() const { return line_; }

 private:
  // std::getline with the recording readers' cap (skeleton::kMaxLineLength):
  // a file without line breaks (/dev/zero) must not take all the memory.
  bool readLine(std::string& line) {
    line.clear();
    std::streambuf* in = in_.rdbuf();
    if (in == nullptr || !in_) return false;
    for (;;) {
      const int c = in->sbumpc();
      if (c == std::char_traits<char>::eof()) {
        in_.setstate(std::ios::eofbit);
        return !line.empty();
      }
      if (c == '\n') return true;
      if (line.size() > skeleton::kMaxLineLength) {
        throw ParseError(name_, line_ + 1, skeleton::kMaxLineLength + 1,
                         "line longer than " + std::to_string(skeleton::kMaxLineLength) + " bytes");
      }
      line.push_back(static_cast<char>(c));
    }
  }

  // Names are printed to terminals: an escape sequence in one would drive
  // the terminal. Tabs are blanks here; a '\r' before the '\n' is gone.
  void refuseControlCharacters(const std::string& line) const {
    for (std::size_t i = 0; i < line.size(); ++i) {
      const unsigned char c = static_cast<unsigned char>(line[i]);
      if ((c < 0x20 && c != '\t') || c == 0x7f) {
        static const char* const hex = "0123456789abcdef";
        fail(i + 1, std::string("control character \\x") + hex[c >> 4] + hex[c & 15] +
                        ": a model file is plain text");
      }
    }
  }

  std::size_t commentBytes_ = 0;
  std::istream& in_;
  std::string name_;
  std::size_t line_ = 0;
  std::vector<Token> tokens_;
  std::size_t next_ = 0;
  std::vector<std::string> comments_;
};

std::vector<double> numbers(Reader& r, std::size_t n, const char* what) {
  std::vector<double> v(n);
  for (double& x : v) x = r.number(what);
  return v;
}

Gaussian readGaussian(Reader& r, std::size_t dims) {
  Gaussian g;
  r.keyword("mean");
  g.mean = numbers(r, dims, "a mean");
  const std::size_t c = r.column();
  r.keyword("variance");
  g.variance = numbers(r, dims, "a variance");
  for (double v : g.variance) {
    if (!(v > 0)) r.fail(c, "variances must be > 0");
  }
  r.endOfLine();
  return g;
}

// The detector section (version 2, and 3 with its kind): a header, then
// per class its levels (and, linear, its bias and weights), then the trees
// of a boosted detector.
void readDetector(Reader& r, ModelSet& m) {
  r.keyword("detector");
  Detector& d = m.detector;
  r.keyword("classes");
  const std::size_t cc = r.column();
  d.classes = std::size_t(r.integer("a class count", 2, 10000));
  if (d.classes != m.gestures.size() + 1) r.fail(cc, "the detector needs one class per gesture, and none");
  r.keyword("inputs");
  const std::size_t ic = r.column();
  d.dims = std::size_t(r.integer("an input count", 1, 100000));
  r.keyword("refractory");
  d.refractoryFrames = std::size_t(r.integer("a refractory frame count", 0, 100000));
  std::size_t trees = 0;
  if (m.version >= 3) {
    r.keyword("kind");
    const std::size_t kc = r.column();
    const std::string kind = r.word("linear or boosted");
    if (kind == "boosted") {
      d.kind = DetectorKind::Boosted;
      r.keyword("trees");
      trees = std::size_t(r.integer("a tree count", 1, 1000000));
    } else if (kind != "linear") {
      r.fail(kc, "expected linear or boosted, got '" + kind + "'");
    }
  }
  r.endOfLine();
  const std::size_t expected = DetectorInput::sizeFor(m.features.size(), m.gestures.size() + 1, d.kind);
  if (d.dims != expected) {
    r.fail(ic, "the detector of " + std::to_string(m.features.size()) + " features and " +
                   std::to_string(m.gestures.size()) + " gestures has " + std::to_string(expected) +
                   " inputs");
  }
  const bool linear = d.kind == DetectorKind::Linear;
  if (linear) {
    d.weights.assign(d.classes * d.dims, 0.0);
    d.bias.assign(d.classes, 0.0);
  }
  for (std::size_t c = 0; c < d.classes; ++c) {
    r.needLine("class");
    r.keyword("class");
    const std::size_t nc = r.column();
    if (std::size_t(r.integer("a class number", 0, 100000)) != c) r.fail(nc, "classes must come in order");
    if (linear) {
      r.keyword("bias");
      d.bias[c] = r.number("a bias");
    }
    r.keyword("on");
    d.on.push_back(r.number("a firing level"));
    r.keyword("off");
    d.off.push_back(r.number("a re-arming level"));
    r.keyword("fires");
    const std::size_t fc = r.column();
    const std::string fires = r.word("detector or posterior");
    if (fires != "detector" && fires != "posterior")
      r.fail(fc, "expected detector or posterior, got '" + fires + "'");
    d.posteriorFires.push_back(fires == "posterior");
    if (linear) {
      r.keyword("weights");
      for (std::size_t i = 0; i < d.dims; ++i) d.weights[c * d.dims + i] = r.number("a weight");
    }
    r.endOfLine();
  }
  for (std::size_t t = 0; t < trees; ++t) {
    r.needLine("tree");
    r.keyword("tree");
    BoostedTree tree;
    tree.cls = std::size_t(r.integer("a class number", 0, long(d.classes) - 1));
    r.keyword("nodes");
    const std::size_t n = std::size_t(r.integer("a node count", 1, 100000));
    r.endOfLine();
    for (std::size_t k = 0; k < n; ++k) {
      r.needLine("split or leaf");
      const std::size_t kc = r.column();
      const std::string what = r.word("split or leaf");
      if (what == "leaf") {
        tree.feature.push_back(-1);
        tree.threshold.push_back(0.0f);
        tree.yes.push_back(-1);
        tree.no.push_back(-1);
        tree.value.push_back(r.number("a leaf value"));
      } else if (what == "split") {
        tree.feature.push_back(int(r.integer("an input index", 0, long(d.dims) - 1)));
        tree.threshold.push_back(float(r.number("a threshold")));
        const std::size_t yc = r.column();
        tree.yes.push_back(int(r.integer("a node index", 0, long(n) - 1)));
        tree.no.push_back(int(r.integer("a node index", 0, long(n) - 1)));
        if (tree.yes.back() <= int(k) || tree.no.back() <= int(k))
          r.fail(yc, "a node's children must come after it");
        tree.value.push_back(0.0);
      } else {
        r.fail(kc, "expected split or leaf, got '" + what + "'");
      }
      r.endOfLine();
    }
    d.trees.push_back(std::move(tree));
  }
  r.needLine("end");
  r.keyword("end");
  r.endOfLine();
}

}  // namespace

ModelSet readModelSet(std::istream& in, const std::string& name) {
  Reader r(in, name);
  ModelSet m;
  if (!r.nextLine()) r.fail(0, "empty model file");
  r.keyword("hammer-gesture-models");
  const std::size_t vc = r.column();
  const long version = r.integer("a version", 0, 1000000);
  if (version < 1 || version > kModelFileVersion) {
    r.fail(vc, "model file version " + std::to_string(version) +
                   " is not supported (this library reads 1 to " + std::to_string(kModelFileVersion) + ")");
  }
  m.version = int(version);
  r.endOfLine();
  r.needLine("frame_period");
  r.keyword("frame_period");
  m.framePeriod = r.number("seconds per frame");
  if (!(m.framePeriod > 0)) r.fail(r.endColumn(), "frame_period must be > 0");
  r.endOfLine();
  r.needLine("velocity_frames");
  r.keyword("velocity_frames");
  m.velocityFrames = std::size_t(r.integer("a frame count", 1, 1000));
  r.endOfLine();
  r.needLine("features");
  r.keyword("features");
  const std::size_t dims = std::size_t(r.integer("a feature count", 1, 1000));
  r.endOfLine();
  for (std::size_t d = 0; d < dims; ++d) {
    r.needLine("feature");
    r.keyword("feature");
    Feature f;
    const std::size_t ac = r.column();
    f.aspect = r.word("an aspect name");
    if (!isBodyStateAspect(f.aspect)) {
      r.fail(ac, "unknown feature '" + f.aspect +
                     "': a body State holds the features of skeleton::bodyFeatureAspects() and "
                     "skeleton::wholeBodyFeatureAspects() and the arm angles of skeleton::armAngleAspects()");
    }
    const std::size_t kc = r.column();
    const std::string kind = r.word("length, velocity or angle");
    if (kind == "length")
      f.kind = FeatureKind::Length;
    else if (kind == "velocity")
      f.kind = FeatureKind::Velocity;
    else if (kind == "angle")
      f.kind = FeatureKind::Angle;
    else
      r.fail(kc, "expected length, velocity or angle, got '" + kind + "'");
    r.endOfLine();
    m.features.push_back(f);
  }
  r.needLine("decision");
  r.keyword("decision");
  DecisionParameters& d = m.decision;
  d.switchProbability = r.number("a switch probability");
  d.temperature = r.number("a temperature");
  d.posteriorOn = r.number("a posterior firing level");
  d.posteriorOff = r.number("a posterior re-arming level");
  d.leak = r.number("a leak");
  d.additiveOn = r.number("an additive firing level");
  d.additiveOff = r.number("an additive re-arming level");
  d.refractoryFrames = std::size_t(r.integer("a refractory frame count", 0, 100000));
  r.endOfLine();

  r.needLine("null");
  r.keyword("null");
  m.null.name = r.word("a name");
  r.keyword("components");
  const std::size_t components = std::size_t(r.integer("a component count", 1, 10000));
  r.keyword("frames");
  m.null.frames = std::size_t(r.integer("a frame count", 0, 2000000000));
  r.endOfLine();
  for (std::size_t c = 0; c < components; ++c) {
    r.needLine("component");
    r.keyword("component");
    const std::size_t wc = r.column();
    const double w = r.number("a weight");
    if (!(w > 0)) r.fail(wc, "weights must be > 0");
    m.null.weights.push_back(w);
    m.null.components.push_back(readGaussian(r, dims));
  }
  while (r.nextLine()) {
    const std::size_t line = r.line();
    if (m.version >= 2 && r.peek() == "detector") {
      readDetector(r, m);
      if (r.nextLine()) r.fail(1, "nothing may follow the detector");
      break;
    }
    r.keyword("gesture");
    GestureTemplate g;
    g.label = int(r.integer("a label", -1000000, 1000000));
    g.name = r.word("a name");
    r.keyword("states");
    const std::size_t states = std::size_t(r.integer("a state count", 2, 10000));
    r.keyword("instances");
    g.instances = std::size_t(r.integer("an instance count", 0, 2000000000));
    r.keyword("action_phase");
    g.actionPhase = r.number("a phase");
    r.keyword("duration_frames");
    g.durationFrames = r.number("a frame count");
    r.keyword("reported");
    g.reported = r.integer("0 or 1", 0, 1) == 1;
    r.endOfLine();
    r.needLine("transitions");
    r.keyword("transitions");
    g.stay = r.number("a probability");
    g.next = r.number("a probability");
    g.skip = r.number("a probability");
    g.restart = r.number("a probability");
    r.endOfLine();
    for (std::size_t k = 0; k < states; ++k) {
      r.needLine("state");
      r.keyword("state");
      g.states.push_back(readGaussian(r, dims));
    }
    r.needLine("end");
    r.keyword("end");
    r.endOfLine();
    m.gestures.push_back(std::move(g));
    try {
      // Checks this gesture now, so that an error names its lines.
      for (const GestureTemplate& o : m.gestures) {
        if (&o != &m.gestures.back() && o.name == m.gestures.back().name) {
          throw UsageError("two gestures named '" + o.name + "'");
        }
      }
    } catch (const UsageError& e) {
      throw ParseError(name, line, 1, e.what());
    }
  }
  m.comments = std::move(r.comments());
  try {
    validate(m);
  } catch (const UsageError& e) {
    throw ParseError(name, 0, 0, e.what());
  }
  return m;
}

ModelSet readModelSet(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ParseError(path, 0, 0, "cannot open the model file");
  return readModelSet(in, path);
}

// ------------------------------------------------------------------ writing

namespace {

void writeGaussian(std::ostream& out, const Gaussian& g) {
  out << "mean";
  for (double v : g.mean) out << ' ' << v;
  out << " variance";
  for (double v : g.variance) out << ' ' << v;
  out << '\n';
}

}  // namespace

void writeModelSet(std::ostream& out, const ModelSet& m) {
  validate(m);
  std::ostringstream s;
  // The file's numbers as readModelSet reads them back (std::from_chars),
  // whatever global C++ locale the program set: no decimal comma, no
  // thousands separator.
  s.imbue(std::locale::classic());
  s << std::setprecision(9);
  s << "hammer-gesture-models " << kModelFileVersion << '\n';
  for (const std::string& c : m.comments) s << "# " << c << '\n';
  s << "frame_period " << m.framePeriod << '\n';
  s << "velocity_frames " << m.velocityFrames << '\n';
  s << "features " << m.features.size() << '\n';
  for (const Feature& f : m.features) s << "feature " << f.aspect << ' ' << featureKindName(f.kind) << '\n';
  const DecisionParameters& d = m.decision;
  s << "decision " << d.switchProbability << ' ' << d.temperature << ' ' << d.posteriorOn << ' '
    << d.posteriorOff << ' ' << d.leak << ' ' << d.additiveOn << ' ' << d.additiveOff << ' '
    << d.refractoryFrames << '\n';
  s << "null \"" << m.null.name << "\" components " << m.null.components.size() << " frames " << m.null.frames
    << '\n';
  for (std::size_t c = 0; c < m.null.components.size(); ++c) {
    s << "component " << m.null.weights[c] << ' ';
    writeGaussian(s, m.null.components[c]);
  }
  for (const GestureTemplate& g : m.gestures) {
    s << "gesture " << g.label << " \"" << g.name << "\" states " << g.states.size() << " instances "
      << g.instances << " action_phase " << g.actionPhase << " duration_frames " << g.durationFrames
      << " reported " << (g.reported ? 1 : 0) << '\n';
    s << "transitions " << g.stay << ' ' << g.next << ' ' << g.skip << ' ' << g.restart << '\n';
    for (const Gaussian& st : g.states) {
      s << "state ";
      writeGaussian(s, st);
    }
    s << "end\n";
  }
  if (!m.detector.empty()) {
    const Detector& d = m.detector;
    const bool linear = d.kind == DetectorKind::Linear;
    s << "detector classes " << d.classes << " inputs " << d.dims << " refractory " << d.refractoryFrames
      << " kind " << (linear ? "linear" : "boosted");
    if (!linear) s << " trees " << d.trees.size();
    s << '\n';
    for (std::size_t c = 0; c < d.classes; ++c) {
      s << "class " << c;
      if (linear) s << " bias " << d.bias[c];
      s << " on " << d.on[c] << " off " << d.off[c] << " fires "
        << (d.firesByPosterior(c) ? "posterior" : "detector");
      if (linear) {
        s << " weights";
        for (std::size_t i = 0; i < d.dims; ++i) s << ' ' << d.weights[c * d.dims + i];
      }
      s << '\n';
    }
    for (const BoostedTree& t : d.trees) {
      s << "tree " << t.cls << " nodes " << t.feature.size() << '\n';
      for (std::size_t k = 0; k < t.feature.size(); ++k) {
        if (t.feature[k] < 0)
          s << "leaf " << t.value[k] << '\n';
        else
          s << "split " << t.feature[k] << ' ' << t.threshold[k] << ' ' << t.yes[k] << ' ' << t.no[k] << '\n';
      }
    }
    s << "end\n";
  }
  out << s.str();
}

void writeModelSet(const std::string& path, const ModelSet& models) {
  std::ofstream out(path);
  if (!out) throw Error("cannot write the model file " + path);
  writeModelSet(out, models);
  out.flush();
  if (!out) throw Error("cannot write the model file " + path);
}

}  // namespace learned
}  // namespace HAMMER
