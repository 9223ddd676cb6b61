#include "bridge.hpp"

#include <algorithm>
#include <cctype>
#include <cstring>
#include <iostream>
#include <vector>

#include "hammer_msgs/msg/dds_/Skeleton_.h"
#include "hri_msgs/msg/dds_/IdsList_.h"
#include "std_msgs/msg/dds_/String_.h"
#include "tf2_msgs/msg/dds_/TFMessage_.h"
#include "visualization_msgs/msg/dds_/MarkerArray_.h"

namespace HAMMER {
namespace ros2 {

// ---------------------------------------------------------------- BodyTopics

namespace {

bool isNameToken(const std::string& s) {
  if (s.empty() || std::isdigit(static_cast<unsigned char>(s[0])) != 0) return false;
  for (const char c : s) {
    if (std::isalnum(static_cast<unsigned char>(c)) == 0 && c != '_') return false;
  }
  return true;
}

}  // namespace

BodyTopics::BodyTopics(Participant& participant, const std::string& prefix, const QosProfile& qos,
                       DiscoveryInfo& discovery)
    : participant_(participant), prefix_(prefix), qos_(qos), discovery_(discovery) {
  ddsTopicName(prefix_ + "/x");  // validates the prefix
}

BodyTopics::Writers* BodyTopics::writersOf(const std::string& body) {
  if (!isNameToken(body)) return nullptr;
  const auto it = writers_.find(body);
  if (it != writers_.end()) return &it->second;
  Writers& w = writers_[body];
  w.events.reset(new EventWriter(participant_, prefix_ + "/" + body + "/events", qos_));
  w.confidences.reset(new ConfidencesWriter(participant_, prefix_ + "/" + body + "/confidences", qos_));
  discovery_.addWriter(w.events->handle());
  discovery_.addWriter(w.confidences->handle());
  discovery_.publish();
  return &w;
}

EventWriter* BodyTopics::events(const std::string& body) {
  Writers* w = writersOf(body);
  return w != nullptr ? w->events.get() : nullptr;
}

ConfidencesWriter* BodyTopics::confidences(const std::string& body) {
  Writers* w = writersOf(body);
  return w != nullptr ? w->confidences.get() : nullptr;
}

// -------------------------------------------------------------- DdsEventSink

DdsEventSink::DdsEventSink(EventWriter& events, BodyIds& ids) : events_(events), ids_(ids) {}

void DdsEventSink::publish(const EventRecord& r) {
  events_.publish(r);
  if (perBody_ != nullptr && !r.body.empty()) {
    if (EventWriter* own = perBody_->events(r.body)) own->publish(r);
  }
}

void DdsEventSink::event(const live::Event& event) {
  EventRecord r;
  r.body = ids_.toRos(event.body);
  r.time = event.time;
  r.kind = live::toString(event.kind);
  r.label = event.kind == live::EventKind::Execution ? live::executionText(event) : event.label;
  r.confidence = event.confidence;
  if (event.kind == live::EventKind::Anticipation) {
    // The message has no field of its own for it: an anticipation's
    // confidence is the lead in seconds (Event.msg).
    for (const auto& n : event.numbers) {
      if (n.first == "lead_s") r.confidence = n.second;
    }
  }
  publish(r);
  ++(event.kind == live::EventKind::Decision       ? decisions_
     : event.kind == live::EventKind::Detection    ? detections_
     : event.kind == live::EventKind::Anticipation ? anticipations_
                                                   : executions_);
}

std::uint64_t DdsEventSink::published(live::EventKind kind) const {
  return kind == live::EventKind::Decision       ? decisions_.load()
         : kind == live::EventKind::Detection    ? detections_.load()
         : kind == live::EventKind::Anticipation ? anticipations_.load()
                                                 : executions_.load();
}

void DdsEventSink::bodyEntered(std::int64_t body, double time) {
  EventRecord r;
  r.body = ids_.toRos(body);
  r.time = time;
  r.kind = "entered";
  r.label = "first frame";
  publish(r);
}

void DdsEventSink::bodyRetired(std::int64_t body, double lastSeen, double now, live::RetireReason reason) {
  (void)now;
  EventRecord r;
  r.body = ids_.toRos(body);
  r.time = lastSeen;
  r.kind = "retired";
  r.label = live::toString(reason);
  publish(r);
}

void DdsEventSink::notice(const std::string& message) {
  EventRecord r;
  r.kind = "notice";
  r.label = message;
  publish(r);
}

void DdsEventSink::malformed(const ParseError& error) {
  EventRecord r;
  r.kind = "rejected";
  r.label = error.what();
  publish(r);
}

// -------------------------------------------------------------------- Bridge

namespace {

DomainOptions domainOf(const BridgeOptions& options) {
  DomainOptions d = options.domain;
  // A group member's participant is dropped by the others one lease after it died.
  if (!options.group.empty()) d.leaseSeconds = options.lease;
  return d;
}

std::string hex(const Guid& guid) {
  static const char digits[] = "0123456789abcdef";
  std::string out;
  for (const std::uint8_t b : guid) {
    out += digits[b >> 4];
    out += digits[b & 15];
  }
  return out;
}

}  // namespace

Bridge::Bridge(const BridgeOptions& options)
    : options_(options),
      participant_(domainOf(options), "enclave=/;"),
      source_(ddsTopicName(options.inputTopic()), options.queue),
      events_(new EventWriter(participant_, options.eventsTopic, options.outputQos)),
      confidences_(options.confidencesTopic.empty()
                       ? nullptr
                       : new ConfidencesWriter(participant_, options.confidencesTopic, options.outputQos)),
      trajectory_(options.trajectoryTopic.empty()
                      ? nullptr
                      : new TrajectoryWriter(participant_, options.trajectoryTopic, options.outputQos)),
      sink_(*events_, ids_) {
  inputTopic_ = ddsTopicName(options.inputTopic());
  const dds_topic_descriptor_t& inputType = options.input == InputKind::Markers    ? markerArrayType()
                                            : options.input == InputKind::Skeleton ? skeletonType()
                                                                                   : tfMessageType();
  inputReader_ = participant_.createReader(inputType, inputTopic_, options.inputQos);
  if (!options.bodiesTopic.empty()) {
    bodiesReader_ = participant_.createReader(hri_msgs_msg_dds__IdsList__desc,
                                              ddsTopicName(options.bodiesTopic), options.outputQos);
  }
  if (options.input == InputKind::Tf && !options.tfStaticTopic.empty()) {
    // tf2_ros's StaticListenerQoS: what robot_state_publisher sent before this reader existed arrives too.
    tfStaticReader_ = participant_.createReader(tfMessageType(), ddsTopicName(options.tfStaticTopic),
                                                QosProfile{true, true, 100, 0});
  }
  if (!options.controlTopic.empty() && options.control) {
    controlReader_ = participant_.createReader(std_msgs_msg_dds__String__desc,
                                               ddsTopicName(options.controlTopic), options.outputQos);
  }
  waitset_ = Entity(dds_create_waitset(participant_.handle()), "dds_create_waitset");
  stopCondition_ = dds_create_guardcondition(participant_.handle());
  if (stopCondition_ < 0) throw DdsError("dds_create_guardcondition", stopCondition_);
  dds_return_t rc = dds_waitset_attach(waitset_.get(), stopCondition_, 0);
  if (rc != DDS_RETCODE_OK) throw DdsError("dds_waitset_attach", rc);
  rc = dds_set_status_mask(inputReader_, DDS_DATA_AVAILABLE_STATUS);
  if (rc != DDS_RETCODE_OK) throw DdsError("dds_set_status_mask", rc);
  rc = dds_waitset_attach(waitset_.get(), inputReader_, inputReader_);
  if (rc != DDS_RETCODE_OK) throw DdsError("dds_waitset_attach", rc);
  for (const dds_entity_t reader : {bodiesReader_, tfStaticReader_, controlReader_}) {
    if (reader == 0) continue;
    rc = dds_set_status_mask(reader, DDS_DATA_AVAILABLE_STATUS);
    if (rc != DDS_RETCODE_OK) throw DdsError("dds_set_status_mask", rc);
    rc = dds_waitset_attach(waitset_.get(), reader, reader);
    if (rc != DDS_RETCODE_OK) throw DdsError("dds_waitset_attach", rc);
  }

  discovery_.reset(
      new DiscoveryInfo(participant_, options.nodeNamespace, options.nodeName, options.discovery));
  discovery_->addReader(inputReader_);
  if (bodiesReader_ != 0) discovery_->addReader(bodiesReader_);
  if (tfStaticReader_ != 0) discovery_->addReader(tfStaticReader_);
  if (controlReader_ != 0) discovery_->addReader(controlReader_);
  discovery_->addWriter(events_->handle());
  if (confidences_) discovery_->addWriter(confidences_->handle());
  if (trajectory_) discovery_->addWriter(trajectory_->handle());
  discovery_->publish();
  if (!options.group.empty()) {
    const std::string node =
        (options.nodeNamespace == "/" ? "" : options.nodeNamespace) + "/" + options.nodeName;
    group_.reset(
        new Group(participant_, options.group, node + "@" + hex(participant_.guid()), options.lease));
    rc = dds_waitset_attach(waitset_.get(), group_->reader(), group_->reader());
    if (rc != DDS_RETCODE_OK) throw DdsError("dds_waitset_attach", rc);
  }
  if (!options.perBodyPrefix.empty()) {
    bodyTopics_.reset(new BodyTopics(participant_, options.perBodyPrefix, options.outputQos, *discovery_));
    sink_.setBodyTopics(bodyTopics_.get());
  }
}

Bridge::~Bridge() { stop(); }

bool Bridge::flush(std::chrono::milliseconds timeout) {
  bool all = true;
  for (const dds_entity_t w : {events_->handle(), confidences_ ? confidences_->handle() : 0,
                               trajectory_ ? trajectory_->handle() : 0}) {
    if (w != 0 && dds_wait_for_acks(w, DDS_MSECS(timeout.count())) != DDS_RETCODE_OK) all = false;
  }
  return all;
}

void Bridge::start() {
  if (thread_.joinable()) return;
  thread_ = std::thread([this] { readLoop(); });
}

void Bridge::stop() {
  // A signal handler's thread and the main thread may both stop the bridge.
  std::lock_guard<std::mutex> lock(stopMutex_);
  if (thread_.joinable()) {
    // The reading thread finishes the source itself when it sees the condition.
    dds_set_guardcondition(stopCondition_, true);
    thread_.join();
  } else {
    source_.finish();
  }
}

void Bridge::readLoop() {
  // No exception may leave this thread: a failure for good ends the source
  // with it, so that the consumer's next() rethrows it.
  try {
    for (;;) {
      dds_attach_t triggered[8];
      // Until this member counts itself in its group, wake up when it does.
      dds_duration_t timeout = DDS_INFINITY;
      if (group_ && !groupSettled_) {
        const auto left = group_->settledAt() - Group::Clock::now();
        timeout =
            std::max<dds_duration_t>(0, std::chrono::duration_cast<std::chrono::nanoseconds>(left).count());
      }
      const dds_return_t n = dds_waitset_wait(waitset_.get(), triggered, 8, timeout);
      if (n < 0) throw DdsError("dds_waitset_wait", n);
      bool stop = false;
      dds_read_guardcondition(stopCondition_, &stop);
      if (stop) break;
      if (group_) {
        bool changed = group_->update();
        if (!groupSettled_ && group_->settled(Group::Clock::now())) changed = groupSettled_ = true;
        if (changed) rebalance();
      }
      // The body list first, so that a frame of a body it just named passes.
      if (bodiesReader_ != 0) takeBodies();
      if (controlReader_ != 0) takeControl();
      takeInput();
    }
    source_.finish();
  } catch (...) {
    source_.finish(std::current_exception());
  }
}

void Bridge::rebalance() {
  const auto now = Group::Clock::now();
  // A body that moved to another member is retired here, behind its frames already queued.
  for (auto it = passedBodies_.begin(); it != passedBodies_.end();) {
    if (!group_->owns(*it, now)) {
      source_.retire(ids_.toHammer(*it));
      it = passedBodies_.erase(it);
    } else {
      ++it;
    }
  }
  std::string text = "group " + group_->name() + ": members";
  for (const std::string& m : group_->members(now)) text += " " + m;
  text += groupSettled_ ? " (this bridge: " + group_->member() + ")"
                        : " (this bridge joins as " + group_->member() + ")";
  EventRecord r;
  r.kind = "notice";
  r.label = text;
  events_->publish(r);
  // Also on the console, in one write (the router's thread prints too).
  std::cerr << ("hammer-ros2: " + text + "\n") << std::flush;
}

bool Bridge::wanted(const std::string& body, Group::Clock::time_point now) {
  if (group_ && !group_->owns(body, now)) return false;
  if (haveBodyList_ && trackedBodies_.count(body) == 0) {
    if (gatedBodies_.insert(body).second) {
      source_.reportError(ParseError(inputTopic_, messages_.load(), 0,
                                     "body \"" + body + "\" is not in the body list " + options_.bodiesTopic +
                                         "; its frames are ignored until it is listed"));
    }
    return false;
  }
  return true;
}

void Bridge::pass(std::vector<BodyFrame>& frames, live::Clock::time_point arrival) {
  for (BodyFrame& f : frames) {
    if (f.frame.trackedCount() == 0) {
      source_.countSkipped();
      continue;
    }
    f.frame.body = ids_.toHammer(f.body);
    passedBodies_.insert(f.body);
    source_.push(f.frame, arrival);
  }
}

void Bridge::takeInput() {
  std::vector<std::string> problems;
  const auto report = [&]() {
    for (const std::string& p : problems)
      source_.reportError(ParseError(inputTopic_, messages_.load(), 0, p));
    problems.clear();
  };
  // The bodies of another member, or not in the body list, are skipped as each message is read.
  const BodyFilter filter = [this](const std::string& body) { return wanted(body, Group::Clock::now()); };
  if (options_.input == InputKind::Markers) {
    takeAllSerialized(inputReader_, [&](const SerializedSample& s) {
      const live::Clock::time_point arrival = live::Clock::now();
      ++messages_;
      std::vector<BodyFrame> frames;
      if (!framesFromMarkersCdr(s.data(), s.size(), frames, problems, filter)) {
        // Not in ROS 2's encoding: Cyclone DDS's deserializer builds the whole message.
        visualization_msgs_msg_dds__MarkerArray_ m;
        std::memset(&m, 0, sizeof m);
        struct Free {
          visualization_msgs_msg_dds__MarkerArray_& m;
          ~Free() { dds_sample_free(&m, &markerArrayType(), DDS_FREE_CONTENTS); }
        } free{m};
        if (s.deserialize(&m)) {
          frames = framesFromMarkers(m, problems, filter);
        } else {
          problems.push_back("a MarkerArray that could not be deserialized");
        }
      }
      report();
      pass(frames, arrival);
    });
  } else if (options_.input == InputKind::Tf) {
    // The fixed joints first, so that the chains of the frames below can use them.
    if (tfStaticReader_ != 0) {
      takeAll<tf2_msgs_msg_dds__TFMessage_>(tfStaticReader_, [&](const tf2_msgs_msg_dds__TFMessage_& m) {
        tfBodies_.takeStatic(m, problems);
        for (const std::string& p : problems)
          source_.reportError(ParseError(ddsTopicName(options_.tfStaticTopic), 0, 0, p));
        problems.clear();
      });
    }
    takeAll<tf2_msgs_msg_dds__TFMessage_>(inputReader_, [&](const tf2_msgs_msg_dds__TFMessage_& m) {
      const live::Clock::time_point arrival = live::Clock::now();
      ++messages_;
      std::vector<BodyFrame> frames = tfBodies_.take(m, problems, filter);
      report();
      pass(frames, arrival);
    });
  } else {
    takeAll<hammer_msgs_msg_dds__Skeleton_>(inputReader_, [&](const hammer_msgs_msg_dds__Skeleton_& m) {
      const live::Clock::time_point arrival = live::Clock::now();
      ++messages_;
      std::vector<BodyFrame> frames = framesFromSkeleton(m, problems, filter);
      report();
      pass(frames, arrival);
    });
  }
}

void Bridge::takeControl() {
  takeAll<std_msgs_msg_dds__String_>(controlReader_, [&](const std_msgs_msg_dds__String_& m) {
    const std::string data = m.data_ != nullptr ? m.data_ : "";
    std::size_t begin = 0;
    while (begin <= data.size()) {
      std::size_t end = data.find('\n', begin);
      if (end == std::string::npos) end = data.size();
      std::string line = data.substr(begin, end - begin);
      if (!line.empty() && line.back() == '\r') line.pop_back();
      if (line.find_first_not_of(" \t") != std::string::npos) options_.control(line);
      begin = end + 1;
    }
  });
}

void Bridge::takeBodies() {
  takeAll<hri_msgs_msg_dds__IdsList_>(bodiesReader_, [&](const hri_msgs_msg_dds__IdsList_& m) {
    ++bodyLists_;
    std::set<std::string> listed;
    for (uint32_t i = 0; i < m.ids_._length; ++i) {
      const char* id = m.ids_._buffer[i];
      if (id != nullptr && *id != '\0') listed.insert(id);
    }
    haveBodyList_ = true;
    trackedBodies_.swap(listed);
    // A body listed again may be held back again later, with a new notice.
    for (const std::string& id : trackedBodies_) gatedBodies_.erase(id);
    // A body the list no longer names is retired now, behind its frames
    // already queued, rather than after the router's absence time.
    for (auto it = passedBodies_.begin(); it != passedBodies_.end();) {
      if (trackedBodies_.count(*it) == 0) {
        source_.retire(ids_.toHammer(*it));
        it = passedBodies_.erase(it);
      } else {
        ++it;
      }
    }
  });
}

}  // namespace ros2
}  // namespace HAMMER
