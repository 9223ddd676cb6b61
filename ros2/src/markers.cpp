#include "markers.hpp"

#include <cmath>
#include <cstdlib>
#include <map>

#include "hammer_msgs/msg/dds_/Skeleton_.h"
#include "util/format.hpp"
#include "visualization_msgs/msg/dds_/MarkerArray_.h"

namespace HAMMER {
namespace ros2 {

namespace {

using skeleton::Joint;

constexpr uint32_t kNanosecondsPerSecond = 1000000000u;

AzureKinectJoint mapped(const char* name, Joint joint) { return {name, true, joint}; }
AzureKinectJoint unmapped(const char* name) { return {name, false, Joint::Head}; }

// Empty if @p p is usable, else why not.
std::string positionProblem(const skeleton::Vector3& p) {
  const std::string text =
      "(" + format::general(p.x) + ", " + format::general(p.y) + ", " + format::general(p.z) + ")";
  if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
    return "position " + text + " is not finite";
  if (std::fabs(p.x) > kMaxCoordinate || std::fabs(p.y) > kMaxCoordinate || std::fabs(p.z) > kMaxCoordinate) {
    return "position " + text + " is out of range (more than " + format::general(kMaxCoordinate) + " m)";
  }
  return "";
}

const char* text(const char* s) { return s != nullptr ? s : ""; }

bool parseDecimal(const std::string& s, std::int64_t& value) {
  if (s.empty() || s.size() > 18) return false;
  for (const char c : s) {
    if (c < '0' || c > '9') return false;
  }
  if (s.size() > 1 && s[0] == '0') return false;  // "007" would not round-trip
  value = std::strtoll(s.c_str(), nullptr, 10);
  return true;
}

}  // namespace

const std::array<AzureKinectJoint, kAzureKinectJointCount>& azureKinectJoints() {
  // k4abt_joint_id_t, in the SDK's order. The SDK names joints from the
  // person's own point of view, as HAMMER does. Its NECK is the joint the
  // Kinect v1 calls shoulder centre (NITE's "neck"), and SPINE_NAVEL the
  // one it calls spine (NITE's "torso"); the chest, clavicles, hand tips,
  // thumbs and face points have no HAMMER joint.
  static const std::array<AzureKinectJoint, kAzureKinectJointCount> table = {{
      mapped("PELVIS", Joint::HipCenter),
      mapped("SPINE_NAVEL", Joint::Spine),
      unmapped("SPINE_CHEST"),
      mapped("NECK", Joint::ShoulderCenter),
      unmapped("CLAVICLE_LEFT"),
      mapped("SHOULDER_LEFT", Joint::LeftShoulder),
      mapped("ELBOW_LEFT", Joint::LeftElbow),
      mapped("WRIST_LEFT", Joint::LeftWrist),
      mapped("HAND_LEFT", Joint::LeftHand),
      unmapped("HANDTIP_LEFT"),
      unmapped("THUMB_LEFT"),
      unmapped("CLAVICLE_RIGHT"),
      mapped("SHOULDER_RIGHT", Joint::RightShoulder),
      mapped("ELBOW_RIGHT", Joint::RightElbow),
      mapped("WRIST_RIGHT", Joint::RightWrist),
      mapped("HAND_RIGHT", Joint::RightHand),
      unmapped("HANDTIP_RIGHT"),
      unmapped("THUMB_RIGHT"),
      mapped("HIP_LEFT", Joint::LeftHip),
      mapped("KNEE_LEFT", Joint::LeftKnee),
      mapped("ANKLE_LEFT", Joint::LeftAnkle),
      mapped("FOOT_LEFT", Joint::LeftFoot),
      mapped("HIP_RIGHT", Joint::RightHip),
      mapped("KNEE_RIGHT", Joint::RightKnee),
      mapped("ANKLE_RIGHT", Joint::RightAnkle),
      mapped("FOOT_RIGHT", Joint::RightFoot),
      mapped("HEAD", Joint::Head),
      unmapped("NOSE"),
      unmapped("EYE_LEFT"),
      unmapped("EAR_LEFT"),
      unmapped("EYE_RIGHT"),
      unmapped("EAR_RIGHT"),
  }};
  return table;
}

std::int64_t BodyIds::toHammer(const std::string& name) {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto it = ids_.find(name);
  if (it != ids_.end()) return it->second;
  std::int64_t id = 0;
  if (!parseDecimal(name, id)) id = next_++;
  ids_.emplace(name, id);
  names_.emplace(id, name);
  return id;
}

std::string BodyIds::toRos(std::int64_t id) const {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto it = names_.find(id);
  return it != names_.end() ? it->second : std::to_string(id);
}

const dds_topic_descriptor_t& markerArrayType() { return visualization_msgs_msg_dds__MarkerArray__desc; }

const dds_topic_descriptor_t& skeletonType() { return hammer_msgs_msg_dds__Skeleton__desc; }

bool secondsOf(int32_t sec, uint32_t nanosec, double& seconds) {
  if (nanosec >= kNanosecondsPerSecond) return false;
  // One correctly rounded division of exact integers: the nearest double to
  // the time, the same value a recording's decimal text parses to.
  seconds = static_cast<double>(static_cast<long long>(sec) * 1000000000LL + nanosec) / 1e9;
  return true;
}

std::vector<BodyFrame> framesFromMarkers(const visualization_msgs_msg_dds__MarkerArray_& message,
                                         std::vector<std::string>& problems) {
  std::vector<BodyFrame> frames;
  std::map<long, std::size_t> slot;  // body id → index in frames
  const auto& markers = message.markers_;
  for (uint32_t i = 0; i < markers._length; ++i) {
    const visualization_msgs_msg_dds__Marker_& m = markers._buffer[i];
    if (m.action_ != 0) continue;  // DELETE / DELETEALL carry no joint
    const std::string where = "marker " + std::to_string(i) + " (id " + std::to_string(m.id_) + ")";
    if (m.id_ < 0) {
      problems.push_back(where + ": negative id");
      continue;
    }
    const long body = m.id_ / kMarkerIdsPerBody;
    const int jointIndex = m.id_ % kMarkerIdsPerBody;
    if (jointIndex >= kAzureKinectJointCount) {
      problems.push_back(where + ": joint index " + std::to_string(jointIndex) +
                         " is not an Azure Kinect joint (0.." + std::to_string(kAzureKinectJointCount - 1) +
                         ")");
      continue;
    }
    auto found = slot.find(body);
    if (found == slot.end()) {
      double time = 0;
      if (!secondsOf(m.header_.stamp_.sec_, m.header_.stamp_.nanosec_, time)) {
        problems.push_back(where + ": header stamp nanosec " + std::to_string(m.header_.stamp_.nanosec_) +
                           " is not below 10^9; body " + std::to_string(body) + " skipped");
        slot.emplace(body, static_cast<std::size_t>(-1));
        continue;
      }
      found = slot.emplace(body, frames.size()).first;
      BodyFrame f;
      f.body = std::to_string(body);
      f.frameId = text(m.header_.frame_id_);
      f.frame.time = time;
      frames.push_back(std::move(f));
    }
    if (found->second == static_cast<std::size_t>(-1)) continue;
    const AzureKinectJoint& joint = azureKinectJoints()[static_cast<std::size_t>(jointIndex)];
    if (!joint.mapped) continue;
    skeleton::Skeleton& frame = frames[found->second].frame;
    const auto& p = m.pose_.position_;
    // Checked as the message has it, so that the report shows the values sent.
    const std::string problem = positionProblem(skeleton::Vector3(p.x_, p.y_, p.z_));
    if (!problem.empty()) {
      problems.push_back(where + ", body " + std::to_string(body) + " " + joint.name + ": " + problem +
                         "; joint left untracked");
      continue;
    }
    if (frame.has(joint.joint)) {
      problems.push_back(where + ", body " + std::to_string(body) + " " + joint.name +
                         ": duplicate joint; the later marker is used");
    }
    frame.set(joint.joint, skeleton::Vector3(-p.x_, -p.y_, p.z_));
  }
  return frames;
}

std::vector<BodyFrame> framesFromSkeleton(const hammer_msgs_msg_dds__Skeleton_& message,
                                          std::vector<std::string>& problems) {
  const std::string body = text(message.body_id_);
  const std::string where = "hammer_msgs/Skeleton of body \"" + body + "\"";
  const uint32_t n = message.joint_names_._length;
  if (message.positions_._length != n || message.tracked_._length != n) {
    problems.push_back(where + ": " + std::to_string(n) + " joint names, " +
                       std::to_string(message.positions_._length) + " positions and " +
                       std::to_string(message.tracked_._length) + " tracked flags; message skipped");
    return {};
  }
  if (body.empty()) {
    problems.push_back(where + ": empty body id; message skipped");
    return {};
  }
  BodyFrame f;
  f.body = body;
  f.frameId = text(message.header_.frame_id_);
  if (!secondsOf(message.header_.stamp_.sec_, message.header_.stamp_.nanosec_, f.frame.time)) {
    problems.push_back(where + ": header stamp nanosec " + std::to_string(message.header_.stamp_.nanosec_) +
                       " is not below 10^9; message skipped");
    return {};
  }
  for (uint32_t i = 0; i < n; ++i) {
    const char* name = text(message.joint_names_._buffer[i]);
    Joint joint;
    if (!skeleton::jointFromName(name, joint)) {
      problems.push_back(where + ": unknown joint name \"" + std::string(name) + "\" ignored");
      continue;
    }
    if (!message.tracked_._buffer[i]) continue;
    const auto& p = message.positions_._buffer[i];
    const skeleton::Vector3 position(p.x_, p.y_, p.z_);
    const std::string problem = positionProblem(position);
    if (!problem.empty()) {
      problems.push_back(where + " " + name + ": " + problem + "; joint left untracked");
      continue;
    }
    f.frame.set(joint, position);
  }
  std::vector<BodyFrame> frames;
  frames.push_back(std::move(f));
  return frames;
}

}  // namespace ros2
}  // namespace HAMMER
