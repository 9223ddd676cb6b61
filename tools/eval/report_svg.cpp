// The SVG timeline of hammer-eval: the evidence of every pair, the events and the ground truth.
#include <algorithm>
#include <filesystem>
#include <ostream>

#include "report.hpp"
#include "util/format.hpp"

namespace HAMMER {
namespace eval {

namespace fs = std::filesystem;
using namespace format;

namespace {

const char* const kColours[] = {"#7f7f7f", "#1f77b4", "#ff7f0e", "#2ca02c", "#d62728",
                                "#9467bd", "#8c564b", "#e377c2", "#17becf", "#bcbd22"};

}  // namespace

void writeSvg(std::ostream& out, const TimelineData& t) {
  const GestureSet& set = t.set;
  const RecordingTrace& tr = t.trace;
  const double width = 1400, left = 60, right = 230, plotTop = 40, plotHeight = 300;
  const double truthTop = plotTop + plotHeight + 30, eventTop = truthTop + 40, height = eventTop + 70;
  const double plotWidth = width - left - right;
  const std::size_t n = tr.times.size();
  const double t0 = n ? tr.times.front() : 0, t1 = n > 1 ? tr.times.back() : t0 + 1;
  auto x = [&](double time) { return left + (time - t0) / (t1 - t0) * plotWidth; };
  auto xf = [&](std::size_t frame) { return x(frame < n ? tr.times[frame] : t1); };
  auto y = [&](double e) { return plotTop + (1.0 - e) * plotHeight; };
  auto colour = [&](int gesture) {
    for (std::size_t i = 0; i < set.models.size(); ++i) {
      if (set.models[i].gesture == gesture && set.models[i].reported) return kColours[i % 10];
    }
    return kColours[0];
  };

  out << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << width << "\" height=\"" << height
      << "\" font-family=\"sans-serif\" font-size=\"12\">\n";
  out << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  out << "<text x=\"" << left << "\" y=\"20\" font-size=\"14\">"
      << xmlEscape(fs::path(t.path).filename().string()) << " (" << xmlEscape(set.name)
      << "): evidence of every pair, ground truth and events</text>\n";
  // Axes, the decision levels and a time grid every 5 s.
  out << "<rect x=\"" << left << "\" y=\"" << plotTop << "\" width=\"" << plotWidth << "\" height=\""
      << plotHeight << "\" fill=\"none\" stroke=\"black\"/>\n";
  for (double level : {set.decision.onLevel, set.decision.offLevel}) {
    out << "<line x1=\"" << left << "\" x2=\"" << left + plotWidth << "\" y1=\"" << y(level) << "\" y2=\""
        << y(level) << "\" stroke=\"#999\" stroke-dasharray=\"4 4\"/>\n";
    out << "<text x=\"" << left - 5 << "\" y=\"" << y(level) + 4 << "\" text-anchor=\"end\">"
        << fixed(level, 2) << "</text>\n";
  }
  for (double rel = 0; t0 + rel <= t1; rel += 5.0) {
    const double s = t0 + rel;
    out << "<line x1=\"" << x(s) << "\" x2=\"" << x(s) << "\" y1=\"" << plotTop + plotHeight << "\" y2=\""
        << plotTop + plotHeight + 5 << "\" stroke=\"black\"/>\n";
    out << "<text x=\"" << x(s) << "\" y=\"" << plotTop + plotHeight + 18 << "\" text-anchor=\"middle\">"
        << fixed(rel, 0) << " s</text>\n";
  }
  // One polyline per pair.
  for (std::size_t m = 0; m < set.models.size(); ++m) {
    out << "<polyline fill=\"none\" stroke-width=\"1.2\" stroke=\"" << kColours[m % 10] << "\""
        << (set.models[m].reported ? "" : " stroke-dasharray=\"3 2\"") << " points=\"";
    for (std::size_t i = 0; i < n; ++i) {
      out << fixed(xf(i), 1) << "," << fixed(y(std::min(1.0, std::max(0.0, tr.evidence[i][m]))), 1) << " ";
    }
    out << "\"/>\n";
    const double ly = plotTop + 14 + double(m) * 16;
    out << "<line x1=\"" << width - right + 10 << "\" x2=\"" << width - right + 30 << "\" y1=\"" << ly - 4
        << "\" y2=\"" << ly - 4 << "\" stroke=\"" << kColours[m % 10] << "\" stroke-width=\"2\""
        << (set.models[m].reported ? "" : " stroke-dasharray=\"3 2\"") << "/>\n";
    out << "<text x=\"" << width - right + 35 << "\" y=\"" << ly << "\">" << xmlEscape(set.models[m].name)
        << "</text>\n";
  }
  // Ground truth: action points as ticks, segments as bars.
  out << "<text x=\"" << left - 5 << "\" y=\"" << truthTop + 14 << "\" text-anchor=\"end\">truth</text>\n";
  for (const TruthItem& item : t.truth) {
    const double a = xf(item.first), b = std::max(xf(item.last), a + 2);
    out << "<rect x=\"" << fixed(a - 1, 1) << "\" y=\"" << truthTop << "\" width=\"" << fixed(b - a + 1, 1)
        << "\" height=\"20\" fill=\"" << colour(item.gesture) << "\"><title>"
        << xmlEscape(gestureName(set, item.gesture)) << " at " << fixed(item.time - t0, 2)
        << " s</title></rect>\n";
  }
  out << "<text x=\"" << left - 5 << "\" y=\"" << eventTop + 14 << "\" text-anchor=\"end\">events</text>\n";
  for (const Event& e : tr.events) {
    const double ex = xf(e.frame);
    out << "<line x1=\"" << fixed(ex, 1) << "\" x2=\"" << fixed(ex, 1) << "\" y1=\"" << plotTop << "\" y2=\""
        << eventTop + 20 << "\" stroke=\"" << colour(e.gesture) << "\" stroke-opacity=\"0.5\"/>\n";
    out << "<circle cx=\"" << fixed(ex, 1) << "\" cy=\"" << eventTop + 10 << "\" r=\"5\" fill=\""
        << colour(e.gesture) << "\"><title>" << xmlEscape(gestureName(set, e.gesture)) << " at "
        << fixed(e.time - t0, 2) << " s</title></circle>\n";
  }
  out << "<text x=\"" << left << "\" y=\"" << height - 12
      << "\">dashed: rest and first-phase pairs (never report events); grey dashed lines: "
         "firing and re-arming levels</text>\n";
  out << "</svg>\n";
}

}  // namespace eval
}  // namespace HAMMER
