#pragma once

/** @file
 * Bodies from ROS4HRI's TF frames (REP-155, hri_fullbody): a body tracker
 * publishes, on /tf (tf2_msgs/TFMessage), the frames of each body's
 * kinematic model (ros4hri/human_description), each named `<link>_<id>`
 * and chained from the body's root `body_<id>`:
 *
 *     body_<id> ─ waist_<id> ─ torso_<id> ─ r_head ─ y_head ─ p_head ─ head_<id>
 *         │                        └─ l_y_shoulder ─ l_p_shoulder ─ l_shoulder_<id> ─ l_elbow_<id> ─
 * l_wrist_<id> │                        └─ r_... (the same, right) └─ l_y_hip ─ l_p_hip ─ l_hip_<id> ─
 * l_knee_<id> ─ l_ankle_<id>   (and r_...)
 *
 * TfBodies keeps the latest transform of every frame it is given, and for
 * each body a message touched composes, for every joint frame it maps, the
 * chain of transforms up to `body_<id>`: the joint's position in the body's
 * own frame. That frame follows REP-103 (x forward, y left, z up, as the
 * person stands); HAMMER's frame is Kinect v1 skeleton space, as seen by a
 * camera the person faces (x to the camera's left, i.e. the person's
 * right; y up; z away from the camera, i.e. behind the person), so
 * (x, y, z) of the body frame becomes (−y, z, −x), a rotation that changes
 * no angle between joints. HAMMER's joints and the frames they come from:
 *
 *     head ← head_<id>              shoulder_center ← torso_<id>   hip_center ← waist_<id>
 *     left_shoulder ← l_shoulder_<id>   left_elbow ← l_elbow_<id>   left_wrist ← l_wrist_<id>
 *     left_hip ← l_hip_<id>         left_knee ← l_knee_<id>        left_ankle ← l_ankle_<id>
 *     (right_... ← r_..._<id>)      spine, feet: none (untracked)
 *     left_hand ← l_hand_<id>, right_hand ← r_hand_<id>, if the tracker sends them
 *
 * The human model has no hand link: its arm ends at the wrist. HAMMER's
 * elbow angle runs to the hand when there is one, else to the wrist, and
 * the difference matters (the shipped recording without its hands gives
 * other decisions and none of its 3 detections), so a tracker that has the
 * hands (MediaPipe's hand landmarks, Azure Kinect) publishes them as
 * `l_hand_<id>` and `r_hand_<id>`, children of the wrists.
 *
 * hri_fullbody's l_ and r_ are the person's own sides, as HAMMER's. A
 * joint whose chain does not reach `body_<id>` (a frame not yet received)
 * is untracked; a body's time is the latest stamp among the transforms of
 * its frames in the message.
 *
 * Thread safety: one thread (the bridge's DDS thread) owns a TfBodies.
 */

#include <map>
#include <string>
#include <vector>

#include "markers.hpp"

// The generated C type (tf2_msgs/msg/TFMessage).
struct tf2_msgs_msg_dds__TFMessage_;

namespace HAMMER {
namespace ros2 {

/** The DDS type tf2_msgs::msg::dds_::TFMessage_. */
const dds_topic_descriptor_t& tfMessageType();

/** Turns TF messages into body frames (see the file comment). */
class TfBodies {
 public:
  /**
   * Remembers the transforms of @p message and returns one frame per body
   * whose joint frames it carries, in order of first appearance; what
   * could not be used is appended to @p problems (a bad stamp, a
   * non-finite or far position) and left out. A body @p wanted refuses
   * gets no frame (its transforms are still remembered, so that its
   * chains are whole the moment it is wanted).
   */
  std::vector<BodyFrame> take(const tf2_msgs_msg_dds__TFMessage_& message, std::vector<std::string>& problems,
                              const BodyFilter& wanted = BodyFilter());

  /**
   * Remembers the transforms of @p message, from /tf_static (the fixed
   * joints robot_state_publisher sends once, transient local), for the
   * chains of later take()s; a static transform starts no frame.
   * Problems as for take().
   */
  void takeStatic(const tf2_msgs_msg_dds__TFMessage_& message, std::vector<std::string>& problems);

  /** The HAMMER joint of frame name @p frame and its body id; false if none. */
  static bool jointOf(const std::string& frame, skeleton::Joint& joint, std::string& body);
  /** The body id of a link of the human model named @p frame other than `body_<id>`; false if none. */
  static bool bodyOf(const std::string& frame, std::string& body);

 private:
  struct Edge {
    std::string parent;
    double translation[3];
    double rotation[4];  // x, y, z, w
    double time;
  };
  // Keeps the usable transforms; with @p order, notes each body a link of the model moved (and its latest
  // stamp).
  void remember(const tf2_msgs_msg_dds__TFMessage_& message, std::vector<std::string>& problems,
                std::vector<std::string>* order, std::map<std::string, double>* times);
  bool positionInBody(const std::string& frame, const std::string& root, skeleton::Vector3& position) const;

  std::map<std::string, Edge> edges_;
};

}  // namespace ros2
}  // namespace HAMMER
