#include "watch.hpp"

#include <array>
#include <chrono>
#include <cmath>
#include <ostream>
#include <utility>

#include <hammer/skeleton/skeleton.hpp>

#include "util/format.hpp"

namespace HAMMER {
namespace tools {

const char* const Watch::kSceneSchema = R"json({
  "title": "foxglove.SceneUpdate",
  "description": "HAMMER's bodies: one entity per body, a sphere per joint, the bones as a line list",
  "type": "object",
  "properties": {
    "deletions": {"type": "array", "items": {"type": "object", "properties": {
      "timestamp": {"$ref": "#/$defs/time"}, "type": {"type": "integer", "description": "0: the entity of this id"},
      "id": {"type": "string"}}}},
    "entities": {"type": "array", "items": {"type": "object", "properties": {
      "timestamp": {"$ref": "#/$defs/time"},
      "frame_id": {"type": "string"},
      "id": {"type": "string", "description": "body/<tracking id>"},
      "lifetime": {"$ref": "#/$defs/time"},
      "frame_locked": {"type": "boolean"},
      "metadata": {"type": "array", "items": {"type": "object", "properties": {
        "key": {"type": "string"}, "value": {"type": "string"}}}},
      "spheres": {"type": "array", "items": {"type": "object", "properties": {
        "pose": {"$ref": "#/$defs/pose"}, "size": {"$ref": "#/$defs/vector"}, "color": {"$ref": "#/$defs/color"}}}},
      "lines": {"type": "array", "items": {"type": "object", "properties": {
        "type": {"type": "integer", "description": "2: line list, a segment per pair of points"},
        "pose": {"$ref": "#/$defs/pose"}, "thickness": {"type": "number"}, "scale_invariant": {"type": "boolean"},
        "points": {"type": "array", "items": {"$ref": "#/$defs/vector"}}, "color": {"$ref": "#/$defs/color"},
        "colors": {"type": "array"}, "indices": {"type": "array"}}}},
      "texts": {"type": "array", "items": {"type": "object", "properties": {
        "pose": {"$ref": "#/$defs/pose"}, "billboard": {"type": "boolean"}, "font_size": {"type": "number"},
        "scale_invariant": {"type": "boolean"}, "color": {"$ref": "#/$defs/color"}, "text": {"type": "string"}}}},
      "arrows": {"type": "array"}, "cubes": {"type": "array"}, "cylinders": {"type": "array"},
      "triangles": {"type": "array"}, "models": {"type": "array"}}}}
  },
  "$defs": {
    "time": {"type": "object", "properties": {"sec": {"type": "integer"}, "nsec": {"type": "integer"}}},
    "vector": {"type": "object", "properties": {"x": {"type": "number"}, "y": {"type": "number"}, "z": {"type": "number"}}},
    "pose": {"type": "object", "properties": {"position": {"$ref": "#/$defs/vector"}, "orientation": {"type": "object",
      "properties": {"x": {"type": "number"}, "y": {"type": "number"}, "z": {"type": "number"}, "w": {"type": "number"}}}}},
    "color": {"type": "object", "properties": {"r": {"type": "number"}, "g": {"type": "number"}, "b": {"type": "number"},
      "a": {"type": "number"}}}
  }
})json";

const char* const Watch::kConfidencesSchema = R"json({
  "title": "hammer.Confidences",
  "description": "The scores of one body's pairs after one of its frames",
  "type": "object",
  "properties": {
    "body": {"type": "integer", "description": "the body's tracking id"},
    "time": {"type": "number", "description": "the frame's timestamp, s"},
    "pairs": {"type": "object", "description": "pair name -> its confidence (Macarena) or score (learned gestures)",
      "additionalProperties": {"type": ["number", "null"]}}
  }
})json";

const char* const Watch::kEventSchema = R"json({
  "title": "hammer.Event",
  "description": "One line of hammer-live --events (docs/live.md, JSON lines)",
  "type": "object",
  "properties": {
    "body": {"type": "integer"}, "time": {"type": "number"},
    "kind": {"type": "string", "enum": ["decision", "detection", "anticipation", "entered", "retired"]},
    "label": {"type": "string"}, "confidence": {"type": ["number", "null"]}, "start": {"type": "number"},
    "index": {"type": "integer"}, "latency_ms": {"type": "number"}, "retired_at": {"type": "number"}
  },
  "additionalProperties": true
})json";

const char* const Watch::kViewSchema = R"json({
  "title": "hammer.View",
  "description": "Every body as last seen, at most ten times a second: what the page draws",
  "type": "object",
  "properties": {
    "time": {"type": "number", "description": "the timestamp of the frame that completed the snapshot, s"},
    "bodies": {"type": "array", "items": {"type": "object", "properties": {
      "body": {"type": "integer"},
      "time": {"type": "number", "description": "the body's last frame, s"},
      "joints": {"type": "array", "description": "tracked joints, [x, y, z] in metres, camera frame",
        "items": {"type": "array", "items": {"type": "number"}}},
      "bones": {"type": "array", "description": "pairs of indices into joints, flattened", "items": {"type": "integer"}},
      "pairs": {"type": "object", "additionalProperties": {"type": ["number", "null"]}}}}}
  }
})json";

namespace {

using skeleton::Joint;

// The joint each joint hangs from; a bone goes to the nearest tracked
// ancestor, so that a skeleton without wrists (NITE) still has its arms.
Joint parentOf(Joint joint, bool& root) {
  root = false;
  switch (joint) {
    case Joint::Head:
    case Joint::Spine:
    case Joint::LeftShoulder:
    case Joint::RightShoulder:
      return Joint::ShoulderCenter;
    case Joint::HipCenter:
      return Joint::Spine;
    case Joint::LeftElbow:
      return Joint::LeftShoulder;
    case Joint::LeftWrist:
      return Joint::LeftElbow;
    case Joint::LeftHand:
      return Joint::LeftWrist;
    case Joint::RightElbow:
      return Joint::RightShoulder;
    case Joint::RightWrist:
      return Joint::RightElbow;
    case Joint::RightHand:
      return Joint::RightWrist;
    case Joint::LeftHip:
    case Joint::RightHip:
      return Joint::HipCenter;
    case Joint::LeftKnee:
      return Joint::LeftHip;
    case Joint::LeftAnkle:
      return Joint::LeftKnee;
    case Joint::LeftFoot:
      return Joint::LeftAnkle;
    case Joint::RightKnee:
      return Joint::RightHip;
    case Joint::RightAnkle:
      return Joint::RightKnee;
    case Joint::RightFoot:
      return Joint::RightAnkle;
    case Joint::ShoulderCenter:
      break;
  }
  root = true;
  return joint;
}

// The bone of @p joint: false if no ancestor of it is tracked.
bool boneOf(const skeleton::Skeleton& s, Joint joint, Joint& from) {
  bool root = false;
  Joint at = parentOf(joint, root);
  while (!root) {
    if (s.has(at)) {
      from = at;
      return true;
    }
    at = parentOf(at, root);
  }
  return false;
}

// Calls @p f(from, to) for every bone of @p s, in joint order: the scene's
// line list and the page's snapshot draw the same bones.
template <typename F>
void forEachBone(const skeleton::Skeleton& s, const F& f) {
  for (const Joint joint : skeleton::allJoints()) {
    Joint from = joint;
    if (s.has(joint) && boneOf(s, joint, from)) f(from, joint);
  }
}

// Colours of bodies, by id (the page uses the same order).
const std::array<std::array<double, 3>, 6> kColours = {{{0.12, 0.47, 0.71},
                                                        {0.84, 0.15, 0.16},
                                                        {0.17, 0.63, 0.17},
                                                        {0.58, 0.40, 0.74},
                                                        {1.00, 0.50, 0.05},
                                                        {0.09, 0.75, 0.81}}};

std::uint64_t nanoseconds(double seconds) {
  return std::isfinite(seconds) && seconds > 0 ? static_cast<std::uint64_t>(std::llround(seconds * 1e9)) : 0;
}

void appendTime(std::string& out, double seconds) {
  const std::uint64_t ns = nanoseconds(seconds);
  out +=
      "{\"sec\":" + std::to_string(ns / 1000000000u) + ",\"nsec\":" + std::to_string(ns % 1000000000u) + "}";
}

// Numbers with @p decimals digits as one JSON value: an object of @p names
// (`{"x":1,"y":2,"z":3}`), or an array (`[1,2,3]`) without names. Every
// vector, colour and joint of the channels is written by it.
template <std::size_t N>
void appendNumbers(std::string& out, const std::array<double, N>& values, int decimals,
                   const std::array<const char*, N>* names = nullptr) {
  out += names != nullptr ? "{" : "[";
  for (std::size_t i = 0; i < N; ++i) {
    if (i != 0) out += ",";
    if (names != nullptr) {
      out += "\"";
      out += (*names)[i];
      out += "\":";
    }
    format::appendJsonNumber(out, values[i], decimals);
  }
  out += names != nullptr ? "}" : "]";
}

const std::array<const char*, 3> kXyz = {{"x", "y", "z"}};
const std::array<const char*, 4> kRgba = {{"r", "g", "b", "a"}};

void appendVector(std::string& out, const skeleton::Vector3& v) {
  appendNumbers<3>(out, {{v.x, v.y, v.z}}, 4, &kXyz);
}

void appendColour(std::string& out, std::int64_t body) {
  const std::size_t n = kColours.size();
  const std::array<double, 3>& c = kColours
      [static_cast<std::size_t>(((body % static_cast<std::int64_t>(n)) + static_cast<std::int64_t>(n))) % n];
  appendNumbers<4>(out, {{c[0], c[1], c[2], 1.0}}, 2, &kRgba);
}

void appendPose(std::string& out, const skeleton::Vector3& position) {
  out += "{\"position\":";
  appendVector(out, position);
  out += ",\"orientation\":{\"x\":0,\"y\":0,\"z\":0,\"w\":1}}";
}

std::string entityId(std::int64_t body) { return "body/" + std::to_string(body); }

// One body's frame as a foxglove.SceneUpdate with one entity.
std::string sceneOf(const skeleton::Skeleton& s) {
  std::string out;
  out.reserve(6144);
  out += "{\"deletions\":[],\"entities\":[{\"timestamp\":";
  appendTime(out, s.time);
  out += ",\"frame_id\":\"camera\",\"id\":";
  format::appendJsonString(out, entityId(s.body));
  out += ",\"lifetime\":{\"sec\":0,\"nsec\":0},\"frame_locked\":false,\"metadata\":[],\"spheres\":[";
  bool first = true;
  for (const Joint joint : skeleton::allJoints()) {
    if (!s.has(joint)) continue;
    out += first ? "{\"pose\":" : ",{\"pose\":";
    first = false;
    appendPose(out, s[joint].position);
    out += ",\"size\":{\"x\":0.06,\"y\":0.06,\"z\":0.06},\"color\":";
    appendColour(out, s.body);
    out += "}";
  }
  out += "],\"lines\":[{\"type\":2,\"pose\":";
  appendPose(out, skeleton::Vector3());
  out += ",\"thickness\":0.02,\"scale_invariant\":false,\"points\":[";
  first = true;
  forEachBone(s, [&](Joint from, Joint to) {
    if (!first) out += ",";
    first = false;
    appendVector(out, s[from].position);
    out += ",";
    appendVector(out, s[to].position);
  });
  out += "],\"color\":";
  appendColour(out, s.body);
  out += ",\"colors\":[],\"indices\":[]}],\"texts\":[";
  if (s.has(Joint::Head)) {
    out += "{\"pose\":";
    appendPose(out, s[Joint::Head].position + skeleton::Vector3(0, 0.2, 0));
    out += ",\"billboard\":true,\"font_size\":14,\"scale_invariant\":true,\"color\":";
    appendColour(out, s.body);
    out += ",\"text\":";
    format::appendJsonString(out, "body " + std::to_string(s.body));
    out += "}";
  }
  out += "],\"arrows\":[],\"cubes\":[],\"cylinders\":[],\"triangles\":[],\"models\":[]}]}";
  return out;
}

// A body's frames pass here on their way to its bank.
class WatchBank : public live::BodyBank {
 public:
  WatchBank(std::unique_ptr<live::BodyBank> bank, Watch& watch) : bank_(std::move(bank)), watch_(watch) {}

  void frame(const live::Frame& frame, live::EventSink& sink) override {
    watch_.skeleton(frame);
    // A frame the bank cannot use throws here: no scores are shown for it.
    bank_->frame(frame, sink);
    watch_.scores(frame, *bank_);
  }
  void retire(live::EventSink& sink) override { bank_->retire(sink); }
  void scores(std::vector<std::string>& names, std::vector<double>& values) const override {
    bank_->scores(names, values);
  }

 private:
  std::unique_ptr<live::BodyBank> bank_;
  Watch& watch_;
};

}  // namespace

// Every channel's messages pass here: formatted only for a channel somebody subscribed to.
template <typename Format>
void Watch::publish(std::uint32_t channel, double time, const Format& format) {
  if (server_.subscribed(channel)) server_.publish(channel, nanoseconds(time), format());
}

// The events as the JSON lines write them, and the retired bodies' scene deletions.
class Watch::Sink : public live::EventSink {
 public:
  explicit Sink(Watch& watch) : watch_(watch) {}
  void event(const live::Event& event) override {
    watch_.publish(watch_.events_, event.time, [&] { return live::JsonLinesSink::format(event); });
  }
  void bodyEntered(std::int64_t body, double time) override {
    watch_.publish(watch_.events_, time, [&] { return live::JsonLinesSink::formatEntered(body, time); });
  }
  void bodyRetired(std::int64_t body, double lastSeen, double now, live::RetireReason reason) override {
    watch_.publish(watch_.events_, lastSeen,
                   [&] { return live::JsonLinesSink::formatRetired(body, lastSeen, now, reason); });
    watch_.deleteBody(body, lastSeen);
  }

 private:
  Watch& watch_;
};

Watch::Watch(FoxgloveOptions options)
    : server_([&options] {
        for (auto& r : watchPage()) options.resources.insert(r);
        return options;
      }()),
      scene_(server_.advertise({"/hammer/scene", "foxglove.SceneUpdate", kSceneSchema})),
      confidences_(server_.advertise({"/hammer/confidences", "hammer.Confidences", kConfidencesSchema})),
      events_(server_.advertise({"/hammer/events", "hammer.Event", kEventSchema})),
      view_(server_.advertise({"/hammer/view", "hammer.View", kViewSchema})),
      sink_(new Sink(*this)) {}

Watch::~Watch() = default;

live::BankFactory Watch::banks(const live::BankFactory& inner) {
  return [inner, this](std::int64_t body) -> std::unique_ptr<live::BodyBank> {
    std::unique_ptr<live::BodyBank> bank = inner(body);
    if (!bank) return nullptr;
    return std::unique_ptr<live::BodyBank>(new WatchBank(std::move(bank), *this));
  };
}

live::EventSink& Watch::sink() { return *sink_; }

void Watch::skeleton(const live::Frame& frame) {
  publish(scene_, frame.skeleton.time, [&] { return sceneOf(frame.skeleton); });
  if (server_.subscribed(view_)) viewSkeleton(frame.skeleton, views_[frame.skeleton.body]);
}

void Watch::scores(const live::Frame& frame, const live::BodyBank& bank) {
  const bool confidences = server_.subscribed(confidences_);
  const bool view = server_.subscribed(view_);
  if (!confidences && !view) return;
  names_.clear();
  values_.clear();
  bank.scores(names_, values_);
  std::string pairs = "{";
  for (std::size_t i = 0; i < names_.size() && i < values_.size(); ++i) {
    if (i != 0) pairs += ",";
    format::appendJsonString(pairs, names_[i]);
    pairs += ":";
    format::appendJsonNumber(pairs, values_[i], 6);
  }
  pairs += "}";
  publish(confidences_, frame.skeleton.time, [&] {
    std::string out = "{\"body\":" + std::to_string(frame.skeleton.body) + ",\"time\":";
    format::appendJsonNumber(out, frame.skeleton.time, 6);
    return out + ",\"pairs\":" + pairs + "}";
  });
  if (view) {
    views_[frame.skeleton.body].pairs = std::move(pairs);
    publishView(frame);
  }
}

void Watch::viewSkeleton(const skeleton::Skeleton& s, BodyView& view) {
  view.time = s.time;
  std::string& out = view.skeleton;
  out.clear();
  out += "\"joints\":[";
  std::array<int, skeleton::kJointCount> at{};
  int n = 0;
  for (const Joint joint : skeleton::allJoints()) {
    if (!s.has(joint)) continue;
    at[skeleton::jointIndex(joint)] = n++;
    const skeleton::Vector3& p = s[joint].position;
    if (n != 1) out += ",";
    appendNumbers<3>(out, {{p.x, p.y, p.z}}, 3);
  }
  out += "],\"bones\":[";
  bool first = true;
  forEachBone(s, [&](Joint from, Joint to) {
    out += first ? "" : ",";
    first = false;
    out +=
        std::to_string(at[skeleton::jointIndex(from)]) + "," + std::to_string(at[skeleton::jointIndex(to)]);
  });
  out += "]";
}

void Watch::publishView(const live::Frame& frame) {
  // At most one snapshot per kViewPeriod of arrival time.
  if (frame.arrival < nextView_) return;
  nextView_ = frame.arrival + std::chrono::duration_cast<live::Clock::duration>(kViewPeriod);
  std::string out = "{\"time\":";
  format::appendJsonNumber(out, frame.skeleton.time, 6);
  out += ",\"bodies\":[";
  bool first = true;
  for (const auto& v : views_) {
    if (v.second.skeleton.empty()) continue;
    out += first ? "{\"body\":" : ",{\"body\":";
    first = false;
    out += std::to_string(v.first) + ",\"time\":";
    format::appendJsonNumber(out, v.second.time, 6);
    out += "," + v.second.skeleton + ",\"pairs\":" + (v.second.pairs.empty() ? "{}" : v.second.pairs) + "}";
  }
  out += "]}";
  server_.publish(view_, nanoseconds(frame.skeleton.time), std::move(out));
}

void Watch::deleteBody(std::int64_t body, double time) {
  views_.erase(body);
  publish(scene_, time, [&] {
    std::string out = "{\"deletions\":[{\"timestamp\":";
    appendTime(out, time);
    out += ",\"type\":0,\"id\":";
    format::appendJsonString(out, entityId(body));
    return out + "}],\"entities\":[]}";
  });
}

void writeWatchSummary(std::ostream& text, const std::string& prefix, const FoxgloveStats& stats) {
  text << prefix << "live view: " << stats.connections << " viewers, " << stats.sent << " messages sent, "
       << stats.dropped << " dropped (slow viewers), " << stats.requests << " page requests\n";
}

void Watch::finish() { server_.finish(); }

std::string Watch::describe() const {
  const std::string address = server_.address();
  return "ws://" + address + " (Foxglove), http://" + address + "/ (the page)";
}

}  // namespace tools
}  // namespace HAMMER
