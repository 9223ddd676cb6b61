#include <hammer/live/events.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ostream>
#include <utility>

#include "util/format.hpp"

namespace HAMMER {
namespace live {

const char* toString(EventKind kind) {
  switch (kind) {
    case EventKind::Decision:
      return "decision";
    case EventKind::Detection:
      return "detection";
    case EventKind::Anticipation:
      return "anticipation";
    case EventKind::Execution:
      return "execution";
  }
  return "detection";
}

const char* toString(RetireReason reason) {
  switch (reason) {
    case RetireReason::Absent:
      return "absent";
    case RetireReason::Capacity:
      return "capacity";
    case RetireReason::Requested:
      return "requested";
    case RetireReason::End:
      return "end";
    case RetireReason::ClockJump:
      return "clock-jump";
  }
  return "unknown";
}

std::string secondsText(double seconds) {
  if (std::fabs(seconds) < 1e9) return format::fixed(seconds, 2);
  return format::general(seconds, 6);
}

// ---------------------------------------------------------------- EventSink

EventSink::~EventSink() = default;
void EventSink::bodyEntered(std::int64_t, double) {}
void EventSink::bodyRetired(std::int64_t, double, double, RetireReason) {}
void EventSink::notice(const std::string&) {}
void EventSink::malformed(const ParseError&) {}
void EventSink::flush() {}

// ---------------------------------------------------------------- FanoutSink

void FanoutSink::add(EventSink& sink) { sinks_.push_back(&sink); }

void FanoutSink::event(const Event& event) {
  for (EventSink* s : sinks_) s->event(event);
}

void FanoutSink::bodyEntered(std::int64_t body, double time) {
  for (EventSink* s : sinks_) s->bodyEntered(body, time);
}

void FanoutSink::bodyRetired(std::int64_t body, double lastSeen, double now, RetireReason reason) {
  for (EventSink* s : sinks_) s->bodyRetired(body, lastSeen, now, reason);
}

void FanoutSink::notice(const std::string& message) {
  for (EventSink* s : sinks_) s->notice(message);
}

void FanoutSink::malformed(const ParseError& error) {
  for (EventSink* s : sinks_) s->malformed(error);
}

void FanoutSink::flush() {
  for (EventSink* s : sinks_) s->flush();
}

// ---------------------------------------------------------------- JsonLinesSink

namespace {

using format::appendJsonNumber;
using format::appendJsonString;

void appendKey(std::string& out, const char* key) {
  out += ",\"";
  out += key;
  out += "\":";
}

}  // namespace

JsonLinesSink::JsonLinesSink(std::ostream& out) : out_(out) {}

std::string JsonLinesSink::format(const Event& event, Clock::time_point now) {
  std::string line = "{\"body\":" + std::to_string(event.body);
  appendKey(line, "time");
  appendJsonNumber(line, event.time, 6);
  appendKey(line, "kind");
  appendJsonString(line, toString(event.kind));
  appendKey(line, "label");
  appendJsonString(line, event.label);
  appendKey(line, "confidence");
  appendJsonNumber(line, event.confidence, 4);
  appendKey(line, "start");
  appendJsonNumber(line, event.startTime, 6);
  appendKey(line, "index");
  line += std::to_string(event.index);
  appendKey(line, "latency_ms");
  appendJsonNumber(line, std::chrono::duration<double, std::milli>(now - event.arrival).count(), 3);
  for (const auto& field : event.text) {
    line += ',';
    appendJsonString(line, field.first);
    line += ':';
    appendJsonString(line, field.second);
  }
  for (const auto& field : event.numbers) {
    line += ',';
    appendJsonString(line, field.first);
    line += ':';
    appendJsonNumber(line, field.second);
  }
  line += '}';
  return line;
}

std::string JsonLinesSink::formatEntered(std::int64_t body, double time) {
  // The fields of the ROS 2 output's lifecycle events: the time of the
  // body's first frame, label "first frame".
  std::string line = "{\"body\":" + std::to_string(body);
  appendKey(line, "time");
  appendJsonNumber(line, time, 6);
  line += ",\"kind\":\"entered\",\"label\":\"first frame\"}";
  return line;
}

std::string JsonLinesSink::formatRetired(std::int64_t body, double lastSeen, double now,
                                         RetireReason reason) {
  // time: the last frame seen (as the ROS 2 output); retired_at: the frame
  // time at which the router retired it; label: why.
  std::string line = "{\"body\":" + std::to_string(body);
  appendKey(line, "time");
  appendJsonNumber(line, lastSeen, 6);
  line += ",\"kind\":\"retired\"";
  appendKey(line, "label");
  appendJsonString(line, toString(reason));
  appendKey(line, "retired_at");
  appendJsonNumber(line, now, 6);
  line += '}';
  return line;
}

void JsonLinesSink::write(std::string line) {
  line_ = std::move(line);
  line_ += '\n';
  out_.write(line_.data(), static_cast<std::streamsize>(line_.size()));
  out_.flush();
}

void JsonLinesSink::event(const Event& event) { write(format(event)); }

void JsonLinesSink::bodyEntered(std::int64_t body, double time) { write(formatEntered(body, time)); }

void JsonLinesSink::bodyRetired(std::int64_t body, double lastSeen, double now, RetireReason reason) {
  write(formatRetired(body, lastSeen, now, reason));
}

void JsonLinesSink::flush() { out_.flush(); }

// ---------------------------------------------------------------- TextSink

std::string executionText(const Event& event) {
  const auto text = [&event](const char* name) {
    for (const auto& t : event.text) {
      if (t.first == name) return t.second;
    }
    return std::string();
  };
  std::string out = event.label + " on " + text("robot") + " " + text("status") + " (execution confidence " +
                    format::fixed(event.confidence, 2);
  for (const auto& n : event.numbers) {
    if (n.first == "error") out += ", " + format::fixed(n.second, 2) + " off in " + text("aspect");
  }
  return out + ")";
}

TextSink::TextSink(std::ostream& out, bool decisions) : out_(out), decisions_(decisions) {}

void TextSink::event(const Event& event) {
  if (event.kind == EventKind::Decision && !decisions_) return;
  const std::string times = secondsText(event.startTime) + "-" + secondsText(event.time) + " s";
  const std::string confidence = format::fixed(event.confidence, 2);
  if (event.kind == EventKind::Execution) {
    out_ << "body " << event.body << "  !!! execution at " << secondsText(event.time)
         << " s: " << executionText(event) << "\n";
    return;
  }
  if (event.kind == EventKind::Decision) {
    out_ << "body " << event.body << "  decision " << event.index << "  " << times << "  " << event.label
         << "  confidence " << confidence << "\n";
  } else if (event.kind == EventKind::Anticipation) {
    // Not a detection: the gesture is seen coming, and may be abandoned.
    out_ << "body " << event.body << "  ... " << event.label << " #" << event.index << " coming  " << times
         << "  confidence " << confidence << "\n";
  } else {
    out_ << "body " << event.body << "  >>> " << event.label << " #" << event.index << " detected  " << times
         << "  confidence " << confidence << "\n";
  }
}

void TextSink::bodyEntered(std::int64_t body, double time) {
  out_ << "body " << body << " entered at " << secondsText(time) << " s\n";
}

void TextSink::bodyRetired(std::int64_t body, double lastSeen, double now, RetireReason reason) {
  out_ << "body " << body << " retired (" << toString(reason) << "): last seen " << secondsText(lastSeen)
       << " s, retired at " << secondsText(now) << " s\n";
}

void TextSink::notice(const std::string& message) { out_ << message << "\n"; }

void TextSink::malformed(const ParseError& error) {
  out_ << "malformed input skipped: " << error.what() << "\n";
}

void TextSink::flush() { out_.flush(); }

// ---------------------------------------------------------------- LatencyRecorder

LatencyRecorder::LatencyRecorder() : histogram_(kBuckets, 0) {}

void LatencyRecorder::event(const Event& event) {
  record(std::chrono::duration<double>(Clock::now() - event.arrival).count());
}

void LatencyRecorder::record(double seconds) {
  std::lock_guard<std::mutex> lock(mutex_);
  ++count_;
  max_ = std::max(max_, seconds);
  const double micros = std::max(0.0, seconds * 1e6);
  if (micros >= static_cast<double>(kBuckets)) {
    ++overflow_;
  } else {
    ++histogram_[static_cast<std::size_t>(micros)];
  }
}

std::uint64_t LatencyRecorder::count() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return count_;
}

double LatencyRecorder::percentile(double q) const {
  std::lock_guard<std::mutex> lock(mutex_);
  if (count_ == 0) return 0;
  const double clamped = std::min(1.0, std::max(0.0, q));
  const std::uint64_t rank = std::max<std::uint64_t>(
      1, static_cast<std::uint64_t>(std::ceil(clamped * static_cast<double>(count_))));
  std::uint64_t seen = 0;
  for (std::size_t b = 0; b < kBuckets; ++b) {
    seen += histogram_[b];
    // The bucket's upper edge, but never more than the largest latency seen.
    if (seen >= rank) return std::min(static_cast<double>(b + 1) * 1e-6, max_);
  }
  return max_;
}

double LatencyRecorder::max() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return max_;
}

}  // namespace live
}  // namespace HAMMER
