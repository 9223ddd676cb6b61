#pragma once

/** @file
 * The bridge's outputs as ROS 2 messages: hammer_msgs/Event,
 * hammer_msgs/Confidences and trajectory_msgs/JointTrajectory writers.
 *
 * Every message's header.stamp is the time of the skeleton frame it comes
 * from (the input's own stamp), so a subscriber relates each output to the
 * input that caused it.
 *
 * Thread safety: publish() may be called from several threads at once.
 */

#include <cstdint>
#include <string>
#include <vector>

#include "dds.hpp"

namespace HAMMER {
namespace ros2 {

/** builtin_interfaces/Time. */
struct RosTime {
  std::int32_t sec = 0;
  std::uint32_t nanosec = 0;
};

/**
 * Seconds → ROS time, through whole nanoseconds (so that secondsOf() gives
 * back a time written with up to 9 decimals exactly); times before 1970 or
 * past 2038 are clamped.
 */
RosTime rosTime(double seconds);

/** One hammer_msgs/Event. */
struct EventRecord {
  std::string body;       ///< body id
  double time = 0;        ///< seconds, the frame's timestamp
  std::string kind;       ///< "decision", "detection" or "rejected" (Event.KIND_*)
  std::string label;      ///< pose pair, gesture name, or what was rejected
  double confidence = 0;  ///< confidence of the chosen pair or gesture; 0 for "rejected"
  std::string frameId;    ///< header.frame_id
};

/** A writer of hammer_msgs/Event. */
class EventWriter {
 public:
  /** @throws DdsError */
  EventWriter(Participant& participant, const std::string& rosTopic, const QosProfile& qos);
  void publish(const EventRecord& event);
  dds_entity_t handle() const { return writer_; }

 private:
  dds_entity_t writer_;
};

/** A writer of hammer_msgs/Confidences. */
class ConfidencesWriter {
 public:
  /** @throws DdsError */
  ConfidencesWriter(Participant& participant, const std::string& rosTopic, const QosProfile& qos);
  /** @param names, values the pairs and their confidences, same length */
  void publish(const std::string& body, double time, const std::vector<std::string>& names,
               const std::vector<double>& values, const std::string& frameId);
  dds_entity_t handle() const { return writer_; }

 private:
  dds_entity_t writer_;
};

/** One point of a joint trajectory. */
struct TrajectoryPoint {
  std::vector<double> positions;  ///< radians, one per joint name
  double timeFromStart = 0;       ///< seconds
};

/** A writer of trajectory_msgs/JointTrajectory (a robot's joint commands). */
class TrajectoryWriter {
 public:
  /** @throws DdsError */
  TrajectoryWriter(Participant& participant, const std::string& rosTopic, const QosProfile& qos);
  /** @throws UsageError if a point has not one position per joint */
  void publish(double time, const std::vector<std::string>& jointNames,
               const std::vector<TrajectoryPoint>& points, const std::string& frameId);
  dds_entity_t handle() const { return writer_; }

 private:
  dds_entity_t writer_;
};

}  // namespace ros2
}  // namespace HAMMER
