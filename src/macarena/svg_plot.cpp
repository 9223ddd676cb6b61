#include <hammer/macarena/svg_plot.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <ostream>
#include <sstream>

#include <hammer/errors.hpp>

#include "util/format.hpp"

namespace HAMMER {
namespace macarena {

namespace {

const char* const kColours[kPoseCount] = {"#7f7f7f", "#1f77b4", "#2ca02c", "#d62728", "#9467bd"};
const char* const kLetters[kPoseCount] = {"R", "E", "C", "H", "P"};

// Fixed-point formatting independent of the stream's state and locale.
std::string num(double v) { return format::fixed(v, 1); }

double asDouble(std::size_t v) { return static_cast<double>(v); }

Pose armPose(const Figure& f, Arm arm) { return arm == Arm::Left ? f.left : f.right; }

}  // namespace

ConfidencePlot::ConfidencePlot(const std::string& title) : title_(title), series_(allPairNames().size()) {}

void ConfidencePlot::addFrame(const ConfidenceMap& confidences, double time) {
  if (frames_ >= kMaxFrames) {
    truncated_ = true;
    return;
  }
  const StringVector& names = allPairNames();
  for (std::size_t i = 0; i < names.size(); ++i) {
    const auto it = confidences.find(names[i]);
    if (it == confidences.end()) {
      throw UsageError("confidence plot: no confidence for the pose pair \"" + names[i] + "\"");
    }
    series_[i].push_back(it->second);
  }
  times_.push_back(time);
  ++frames_;
}

void ConfidencePlot::addTruth(const Figure& truth) {
  if (truncated_) return;
  truth_.resize(frames_ > 0 ? frames_ - 1 : 0, truth);
  truth_.push_back(truth);
}

void ConfidencePlot::addDecision(const IntervalDecision& decision) {
  if (decision.lastFrame < kMaxFrames) decisions_.push_back(decision);
}

void ConfidencePlot::addDetection(const DanceDetection& detection) {
  if (detection.lastFrame < kMaxFrames) detections_.push_back(detection);
}

void ConfidencePlot::write(std::ostream& out) const {
  const double left = 80, right = 170, top = 66, panelHeight = 240, stripHeight = 14, gap = 70;
  const double xs = frames_ == 0 ? 1.0 : std::max(0.25, std::min(3.0, 3000.0 / asDouble(frames_)));
  const double plotWidth = std::max(1.0, asDouble(frames_) * xs);
  const double width = left + plotWidth + right;
  const double panelBlock = panelHeight + 3 * stripHeight + 8 + gap;
  const double height = top + 2 * panelBlock;

  double maxValue = 1.0;
  for (const auto& s : series_) {
    for (double v : s) maxValue = std::max(maxValue, v);
  }
  // The y axis: four to five ticks on a round step, the top a multiple of it.
  double yStep = 0.25;
  for (double candidate :
       {0.25, 0.5, 1.0, 2.0, 2.5, 5.0, 10.0, 20.0, 25.0, 50.0, 100.0, 1e3, 1e4, 1e5, 1e6}) {
    yStep = candidate;
    if (maxValue / candidate <= 5) break;
  }
  maxValue = std::ceil(maxValue / yStep - 1e-9) * yStep;
  // The x axis is time since the first frame: frame f is drawn at its own
  // timestamp (a tracking gap is a gap), frame `frames_` one frame period
  // after the last.
  const double t0 = times_.empty() ? 0 : times_.front();
  const double period =
      times_.size() > 1 ? std::max(1e-6, (times_.back() - t0) / asDouble(times_.size() - 1)) : 1.0 / 30;
  const double span = times_.empty() ? 1 : times_.back() + period - t0;
  const auto timeOf = [&](double frame) {
    const std::size_t f = static_cast<std::size_t>(std::max(0.0, frame));
    if (f < times_.size()) return times_[f] + (frame - asDouble(f)) * period;
    return (times_.empty() ? 0 : times_.back()) + (frame - asDouble(times_.size()) + 1) * period;
  };
  const auto xAtTime = [&](double time) { return left + (time - t0) / span * plotWidth; };
  const auto x = [&](double frame) { return xAtTime(timeOf(frame)); };

  out << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << num(width) << "\" height=\"" << num(height)
      << "\" viewBox=\"0 0 " << num(width) << ' ' << num(height)
      << "\" font-family=\"sans-serif\" font-size=\"11\">\n"
      << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
      << "<text x=\"" << num(left) << "\" y=\"22\" font-size=\"15\">" << format::xmlEscape(title_)
      << "</text>\n"
      << "<text x=\"" << num(left)
      << "\" y=\"38\">confidence of each pose pair per frame; dashed"
         " lines: decisions (every interval, then reset); strips: decision, ground truth;"
         " shaded: detected Macarena performances</text>\n";

  for (const Arm arm : kArms) {
    const std::size_t a = arm == Arm::Left ? 0 : 1;
    const double y0 = top + asDouble(a) * panelBlock;  // top of the panel
    const auto y = [&](double v) { return y0 + panelHeight - v / maxValue * panelHeight; };

    for (const DanceDetection& d : detections_) {
      out << "<rect x=\"" << num(x(asDouble(d.firstFrame))) << "\" y=\"" << num(y0) << "\" width=\""
          << num(x(asDouble(d.lastFrame + 1)) - x(asDouble(d.firstFrame))) << "\" height=\""
          << num(panelHeight) << "\" fill=\"#ffe9a8\"/>\n"
          << "<text x=\"" << num(x(asDouble(d.firstFrame)) + 3) << "\" y=\"" << num(y0 + 12)
          << "\">Macarena #" << d.number << "</text>\n";
    }
    out << "<rect x=\"" << num(left) << "\" y=\"" << num(y0) << "\" width=\"" << num(plotWidth)
        << "\" height=\"" << num(panelHeight) << "\" fill=\"none\" stroke=\"black\"/>\n"
        << "<text x=\"" << num(left) << "\" y=\"" << num(y0 - 5) << "\" font-size=\"13\">" << armName(arm)
        << " arm</text>\n";
    for (int tick = 0; tick * yStep <= maxValue + 1e-9; ++tick) {
      const double v = tick * yStep;
      out << "<line x1=\"" << num(left - 4) << "\" y1=\"" << num(y(v)) << "\" x2=\"" << num(left)
          << "\" y2=\"" << num(y(v)) << "\" stroke=\"#444444\"/>\n"
          << "<text x=\"" << num(left - 6) << "\" y=\"" << num(y(v) + 4) << "\" text-anchor=\"end\">"
          << format::fixed(v, yStep < 1 ? 2 : 0) << "</text>\n";
    }
    for (const IntervalDecision& d : decisions_) {
      const double xd = x(asDouble(d.lastFrame + 1));
      out << "<line x1=\"" << num(xd) << "\" y1=\"" << num(y0) << "\" x2=\"" << num(xd) << "\" y2=\""
          << num(y0 + panelHeight) << "\" stroke=\"#bbbbbb\" stroke-dasharray=\"3,3\"/>\n";
    }
    for (Pose pose : kPoses) {
      const std::vector<double>& s = series_[a * kPoseCount + poseIndex(pose)];
      if (s.empty()) continue;
      out << "<polyline fill=\"none\" stroke-width=\"1.2\" stroke=\"" << kColours[poseIndex(pose)]
          << "\" points=\"";
      for (std::size_t f = 0; f < s.size(); ++f) {
        out << num(x(asDouble(f))) << ',' << num(y(s[f])) << ' ';
      }
      out << "\"/>\n";
    }
    // Strip 1: the decision of each interval, a letter per pose.
    const double s1 = y0 + panelHeight + 4;
    out << "<text x=\"" << num(left - 5) << "\" y=\"" << num(s1 + 11)
        << "\" text-anchor=\"end\">decision</text>\n";
    for (const IntervalDecision& d : decisions_) {
      const Pose p = armPose(d.figure, arm);
      const double w = x(asDouble(d.lastFrame + 1)) - x(asDouble(d.firstFrame));
      out << "<rect x=\"" << num(x(asDouble(d.firstFrame))) << "\" y=\"" << num(s1) << "\" width=\"" << num(w)
          << "\" height=\"" << num(stripHeight) << "\" fill=\"" << kColours[poseIndex(p)]
          << "\" stroke=\"white\" stroke-width=\"0.5\"/>\n";
      if (w >= 8) {
        out << "<text x=\"" << num(x(asDouble(d.firstFrame)) + w / 2) << "\" y=\"" << num(s1 + 11)
            << "\" text-anchor=\"middle\" fill=\"white\" font-size=\"10\">" << kLetters[poseIndex(p)]
            << "</text>\n";
      }
    }
    // Strip 2: the ground truth, run-length encoded.
    const double s2 = s1 + stripHeight + 2;
    if (!truth_.empty()) {
      out << "<text x=\"" << num(left - 5) << "\" y=\"" << num(s2 + 11)
          << "\" text-anchor=\"end\">truth</text>\n";
      std::size_t start = 0;
      for (std::size_t f = 1; f <= truth_.size(); ++f) {
        if (f < truth_.size() && armPose(truth_[f], arm) == armPose(truth_[start], arm)) continue;
        out << "<rect x=\"" << num(x(asDouble(start))) << "\" y=\"" << num(s2) << "\" width=\""
            << num(x(asDouble(f)) - x(asDouble(start))) << "\" height=\"" << num(stripHeight) << "\" fill=\""
            << kColours[poseIndex(armPose(truth_[start], arm))] << "\"/>\n";
        start = f;
      }
    }
    // Time axis: a tick and label about every 100 px, on a round number of
    // seconds; the axis title on a row of its own, under the labels.
    const double s3 = s2 + stripHeight + 4;
    const double pixelsPerSecond = plotWidth / span;
    double step = 1200;
    for (double candidate : {0.5, 1.0, 2.0, 5.0, 10.0, 15.0, 30.0, 60.0, 120.0, 300.0, 600.0, 1200.0}) {
      step = candidate;
      if (candidate * pixelsPerSecond >= 100) break;
    }
    for (int k = 0; asDouble(static_cast<std::size_t>(k)) * step <= span + 1e-9; ++k) {
      const double seconds = k * step;
      const double tx = xAtTime(t0 + seconds);
      out << "<line x1=\"" << num(tx) << "\" y1=\"" << num(s3) << "\" x2=\"" << num(tx) << "\" y2=\""
          << num(s3 + 5) << "\" stroke=\"black\"/>\n"
          << "<text x=\"" << num(tx) << "\" y=\"" << num(s3 + 17) << "\" text-anchor=\"middle\">"
          << format::fixed(seconds, step < 1 ? 1 : 0) << "</text>\n";
    }
    out << "<text x=\"" << num(left + plotWidth / 2) << "\" y=\"" << num(s3 + 32)
        << "\" text-anchor=\"middle\">time since the first frame (s)</text>\n";
  }

  // Legend.
  const double lx = left + plotWidth + 15;
  for (Pose pose : kPoses) {
    const double ly = top + 15 + 18 * asDouble(poseIndex(pose));
    out << "<rect x=\"" << num(lx) << "\" y=\"" << num(ly - 9) << "\" width=\"12\" height=\"12\""
        << " fill=\"" << kColours[poseIndex(pose)] << "\"/>\n"
        << "<text x=\"" << num(lx + 17) << "\" y=\"" << num(ly + 1) << "\">" << kLetters[poseIndex(pose)]
        << "  " << poseName(pose) << "</text>\n";
  }
  out << "</svg>\n";
}

void ConfidencePlot::writeCsv(std::ostream& out) const {
  const StringVector& names = allPairNames();
  out << "frame,time";
  for (const std::string& name : names) out << ',' << name;
  if (!truth_.empty()) out << ",truth_left,truth_right";
  out << '\n';
  for (std::size_t f = 0; f < frames_; ++f) {
    // std::to_string: no thousands separator, whatever locale the caller's stream has.
    out << std::to_string(f) << ',' << format::fixed(times_[f], 6);
    for (std::size_t i = 0; i < names.size(); ++i) out << ',' << format::fixed(series_[i][f], 6);
    if (!truth_.empty()) {
      const Figure& t = f < truth_.size() ? truth_[f] : truth_.back();
      out << ',' << poseName(t.left) << ',' << poseName(t.right);
    }
    out << '\n';
  }
}

void ConfidencePlot::writeFile(const std::string& path) const {
  std::ofstream file(path);
  if (!file) throw Error("cannot write the confidence plot to " + path);
  write(file);
  file.flush();
  if (!file) throw Error("error while writing the confidence plot to " + path);
}

}  // namespace macarena
}  // namespace HAMMER
