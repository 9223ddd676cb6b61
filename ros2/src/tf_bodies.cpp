#include "tf_bodies.hpp"

#include <cmath>

#include "tf2_msgs/msg/dds_/TFMessage_.h"

namespace HAMMER {
namespace ros2 {

namespace {

using skeleton::Joint;

struct FrameJoint {
  const char* prefix;
  Joint joint;
};

const FrameJoint kFrames[] = {
    {"head_", Joint::Head},
    {"torso_", Joint::ShoulderCenter},
    {"waist_", Joint::HipCenter},
    {"l_shoulder_", Joint::LeftShoulder},
    {"l_elbow_", Joint::LeftElbow},
    {"l_wrist_", Joint::LeftWrist},
    {"r_shoulder_", Joint::RightShoulder},
    {"r_elbow_", Joint::RightElbow},
    {"r_wrist_", Joint::RightWrist},
    {"l_hand_", Joint::LeftHand},
    {"r_hand_", Joint::RightHand},
    {"l_hip_", Joint::LeftHip},
    {"l_knee_", Joint::LeftKnee},
    {"l_ankle_", Joint::LeftAnkle},
    {"r_hip_", Joint::RightHip},
    {"r_knee_", Joint::RightKnee},
    {"r_ankle_", Joint::RightAnkle},
};

// The other links of ros4hri/human_description: they carry no HAMMER joint
// but lie on the chains (the yaw and pitch links of the shoulders and hips,
// the neck's roll, yaw and pitch); a transform of one touches its body.
const char* const kLinks[] = {"r_head_",       "y_head_",       "p_head_",       "l_y_shoulder_",
                              "l_p_shoulder_", "r_y_shoulder_", "r_p_shoulder_", "l_y_hip_",
                              "l_p_hip_",      "r_y_hip_",      "r_p_hip_"};

// A chain longer than this is a loop in the frames.
constexpr int kMaxDepth = 64;

// v rotated by the unit quaternion q (x, y, z, w).
void rotate(const double q[4], double v[3]) {
  const double x = q[0], y = q[1], z = q[2], w = q[3];
  // t = 2 q_vec × v; v' = v + w t + q_vec × t
  const double tx = 2 * (y * v[2] - z * v[1]);
  const double ty = 2 * (z * v[0] - x * v[2]);
  const double tz = 2 * (x * v[1] - y * v[0]);
  const double rx = v[0] + w * tx + (y * tz - z * ty);
  const double ry = v[1] + w * ty + (z * tx - x * tz);
  const double rz = v[2] + w * tz + (x * ty - y * tx);
  v[0] = rx;
  v[1] = ry;
  v[2] = rz;
}

}  // namespace

const dds_topic_descriptor_t& tfMessageType() { return tf2_msgs_msg_dds__TFMessage__desc; }

bool TfBodies::jointOf(const std::string& frame, Joint& joint, std::string& body) {
  for (const FrameJoint& f : kFrames) {
    const std::string prefix = f.prefix;
    if (frame.size() > prefix.size() && frame.compare(0, prefix.size(), prefix) == 0) {
      joint = f.joint;
      body = frame.substr(prefix.size());
      return true;
    }
  }
  return false;
}

bool TfBodies::positionInBody(const std::string& frame, const std::string& root,
                              skeleton::Vector3& position) const {
  double p[3] = {0, 0, 0};
  std::string at = frame;
  for (int depth = 0; at != root; ++depth) {
    const auto it = edges_.find(at);
    if (it == edges_.end() || depth == kMaxDepth) return false;
    // The transform gives the child's pose in the parent: p_parent = R p_child + t.
    rotate(it->second.rotation, p);
    for (int i = 0; i < 3; ++i) p[i] += it->second.translation[i];
    at = it->second.parent;
  }
  // REP-103 body frame (x forward, y left, z up) → HAMMER's (x right of the person, y up, z behind).
  position = skeleton::Vector3(-p[1], p[2], -p[0]);
  return true;
}

bool TfBodies::bodyOf(const std::string& frame, std::string& body) {
  Joint joint;
  if (jointOf(frame, joint, body)) return true;
  for (const char* link : kLinks) {
    const std::string prefix = link;
    if (frame.size() > prefix.size() && frame.compare(0, prefix.size(), prefix) == 0) {
      body = frame.substr(prefix.size());
      return true;
    }
  }
  return false;
}

void TfBodies::remember(const tf2_msgs_msg_dds__TFMessage_& message, std::vector<std::string>& problems,
                        std::vector<std::string>* order, std::map<std::string, double>* times) {
  for (uint32_t i = 0; i < message.transforms_._length; ++i) {
    const geometry_msgs_msg_dds__TransformStamped_& t = message.transforms_._buffer[i];
    const std::string child = t.child_frame_id_ != nullptr ? t.child_frame_id_ : "";
    const std::string parent = t.header_.frame_id_ != nullptr ? t.header_.frame_id_ : "";
    double time = 0;
    if (!secondsOf(t.header_.stamp_.sec_, t.header_.stamp_.nanosec_, time)) {
      problems.push_back("transform " + std::to_string(i) + " (" + child +
                         "): the stamp's nanoseconds are not below 10^9");
      continue;
    }
    const auto& tr = t.transform_.translation_;
    const auto& q = t.transform_.rotation_;
    const double values[7] = {tr.x_, tr.y_, tr.z_, q.x_, q.y_, q.z_, q.w_};
    bool finite = true;
    for (const double v : values) finite = finite && std::isfinite(v);
    const double norm = std::sqrt(q.x_ * q.x_ + q.y_ * q.y_ + q.z_ * q.z_ + q.w_ * q.w_);
    if (!finite || norm < 1e-9 || std::fabs(tr.x_) > kMaxCoordinate || std::fabs(tr.y_) > kMaxCoordinate ||
        std::fabs(tr.z_) > kMaxCoordinate) {
      problems.push_back("transform " + std::to_string(i) + " (" + child +
                         "): not finite, out of range (more than 100 m) or without a rotation");
      continue;
    }
    if (child.empty()) continue;
    Edge e{parent, {tr.x_, tr.y_, tr.z_}, {q.x_ / norm, q.y_ / norm, q.z_ / norm, q.w_ / norm}, time};
    edges_[child] = e;
    // The root's own pose (body_<id> in the camera's frame) moves no joint
    // within the body: hri_fullbody sends it apart from the joints, and a
    // frame for it would repeat the last joints at a new time.
    std::string body;
    if (order == nullptr || !bodyOf(child, body)) continue;
    const auto known = times->find(body);
    if (known == times->end()) {
      order->push_back(body);
      (*times)[body] = time;
    } else if (time > known->second) {
      known->second = time;
    }
  }
}

void TfBodies::takeStatic(const tf2_msgs_msg_dds__TFMessage_& message, std::vector<std::string>& problems) {
  remember(message, problems, nullptr, nullptr);
}

std::vector<BodyFrame> TfBodies::take(const tf2_msgs_msg_dds__TFMessage_& message,
                                      std::vector<std::string>& problems, const BodyFilter& wanted) {
  std::vector<std::string> order;
  std::map<std::string, double> times;
  remember(message, problems, &order, &times);
  std::vector<BodyFrame> out;
  for (const std::string& body : order) {
    // Composing the chains is the cost of a body: none for one not wanted.
    if (wanted && !wanted(body)) continue;
    BodyFrame f;
    f.body = body;
    f.frameId = "body_" + body;
    f.frame.time = times[body];
    for (const FrameJoint& j : kFrames) {
      skeleton::Vector3 p;
      if (positionInBody(std::string(j.prefix) + body, f.frameId, p)) f.frame.set(j.joint, p);
    }
    out.push_back(f);
  }
  return out;
}

}  // namespace ros2
}  // namespace HAMMER
