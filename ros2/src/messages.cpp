#include "messages.hpp"

#include <cmath>
#include <limits>

#include "builtin_interfaces/msg/dds_/Time_.h"
#include "hammer_msgs/msg/dds_/Confidences_.h"
#include "hammer_msgs/msg/dds_/Event_.h"
#include "trajectory_msgs/msg/dds_/JointTrajectory_.h"

namespace HAMMER {
namespace ros2 {

namespace {

builtin_interfaces_msg_dds__Time_ stamp(double seconds) {
  const RosTime t = rosTime(seconds);
  return {t.sec, t.nanosec};
}

// The generated C types hold non-const char*; dds_write only reads them.
char* borrow(const std::string& s) { return const_cast<char*>(s.c_str()); }

std::vector<char*> borrowAll(const std::vector<std::string>& strings) {
  std::vector<char*> out;
  out.reserve(strings.size());
  for (const std::string& s : strings) out.push_back(borrow(s));
  return out;
}

uint32_t length(std::size_t n) {
  if (n > std::numeric_limits<uint32_t>::max()) throw UsageError("sequence too long for a DDS message");
  return static_cast<uint32_t>(n);
}

}  // namespace

RosTime rosTime(double seconds) {
  RosTime t;
  if (!(seconds > 0)) return t;
  if (seconds >= static_cast<double>(std::numeric_limits<int32_t>::max())) {
    t.sec = std::numeric_limits<int32_t>::max();
    return t;
  }
  // Whole nanoseconds first: a time written with up to 9 decimals survives
  // the round trip through (sec, nanosec) exactly (see secondsOf()).
  const long long ns = std::llround(seconds * 1e9);
  t.sec = static_cast<int32_t>(ns / 1000000000LL);
  t.nanosec = static_cast<uint32_t>(ns % 1000000000LL);
  return t;
}

EventWriter::EventWriter(Participant& participant, const std::string& rosTopic, const QosProfile& qos)
    : writer_(participant.createWriter(hammer_msgs_msg_dds__Event__desc, ddsTopicName(rosTopic), qos)) {}

void EventWriter::publish(const EventRecord& event) {
  hammer_msgs_msg_dds__Event_ m;
  m.header_.stamp_ = stamp(event.time);
  m.header_.frame_id_ = borrow(event.frameId);
  m.body_id_ = borrow(event.body);
  m.kind_ = borrow(event.kind);
  m.label_ = borrow(event.label);
  m.confidence_ = event.confidence;
  write(writer_, &m, "hammer_msgs/Event");
}

ConfidencesWriter::ConfidencesWriter(Participant& participant, const std::string& rosTopic,
                                     const QosProfile& qos)
    : writer_(participant.createWriter(hammer_msgs_msg_dds__Confidences__desc, ddsTopicName(rosTopic), qos)) {
}

void ConfidencesWriter::publish(const std::string& body, double time, const std::vector<std::string>& names,
                                const std::vector<double>& values, const std::string& frameId) {
  if (names.size() != values.size()) throw UsageError("Confidences: as many values as pair names are needed");
  std::vector<char*> borrowed = borrowAll(names);
  hammer_msgs_msg_dds__Confidences_ m;
  m.header_.stamp_ = stamp(time);
  m.header_.frame_id_ = borrow(frameId);
  m.body_id_ = borrow(body);
  m.pair_names_ = {length(borrowed.size()), length(borrowed.size()), borrowed.data(), false};
  m.values_ = {length(values.size()), length(values.size()), const_cast<double*>(values.data()), false};
  write(writer_, &m, "hammer_msgs/Confidences");
}

TrajectoryWriter::TrajectoryWriter(Participant& participant, const std::string& rosTopic,
                                   const QosProfile& qos)
    : writer_(participant.createWriter(trajectory_msgs_msg_dds__JointTrajectory__desc, ddsTopicName(rosTopic),
                                       qos)) {}

void TrajectoryWriter::publish(double time, const std::vector<std::string>& jointNames,
                               const std::vector<TrajectoryPoint>& points, const std::string& frameId) {
  std::vector<char*> names = borrowAll(jointNames);
  std::vector<trajectory_msgs_msg_dds__JointTrajectoryPoint_> out(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    const TrajectoryPoint& p = points[i];
    if (p.positions.size() != jointNames.size()) {
      throw UsageError("JointTrajectory point " + std::to_string(i) + " has " +
                       std::to_string(p.positions.size()) + " positions for " +
                       std::to_string(jointNames.size()) + " joints");
    }
    trajectory_msgs_msg_dds__JointTrajectoryPoint_& o = out[i];
    o.positions_ = {length(p.positions.size()), length(p.positions.size()),
                    const_cast<double*>(p.positions.data()), false};
    o.velocities_ = {0, 0, nullptr, false};
    o.accelerations_ = {0, 0, nullptr, false};
    o.effort_ = {0, 0, nullptr, false};
    const RosTime t = rosTime(p.timeFromStart);
    o.time_from_start_.sec_ = t.sec;
    o.time_from_start_.nanosec_ = t.nanosec;
  }
  trajectory_msgs_msg_dds__JointTrajectory_ m;
  m.header_.stamp_ = stamp(time);
  m.header_.frame_id_ = borrow(frameId);
  m.joint_names_ = {length(names.size()), length(names.size()), names.data(), false};
  m.points_ = {length(out.size()), length(out.size()), out.data(), false};
  write(writer_, &m, "trajectory_msgs/JointTrajectory");
}

}  // namespace ros2
}  // namespace HAMMER
