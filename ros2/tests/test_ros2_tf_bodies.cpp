// ROS4HRI TF frames to HAMMER skeletons (tf_bodies.hpp): chains composed
// with their rotations, REP-103 axes to HAMMER's, frames of several bodies,
// chains that do not reach the body's root, and bad transforms.

#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "tf2_msgs/msg/dds_/TFMessage_.h"
#include "tf_bodies.hpp"

namespace {

using namespace HAMMER;
using skeleton::Joint;

struct Transform {
  std::string child, parent;
  double t[3];
  double q[4];  // x, y, z, w
  std::uint32_t nanosec = 0;
};

// A TFMessage borrowing @p transforms' strings (the test keeps them alive).
std::vector<geometry_msgs_msg_dds__TransformStamped_> wire(std::vector<Transform>& transforms) {
  std::vector<geometry_msgs_msg_dds__TransformStamped_> out(transforms.size());
  for (std::size_t i = 0; i < transforms.size(); ++i) {
    Transform& t = transforms[i];
    auto& w = out[i];
    w = geometry_msgs_msg_dds__TransformStamped_();
    w.header_.stamp_.sec_ = 10;
    w.header_.stamp_.nanosec_ = t.nanosec;
    w.header_.frame_id_ = &t.parent[0];
    w.child_frame_id_ = &t.child[0];
    w.transform_.translation_ = {t.t[0], t.t[1], t.t[2]};
    w.transform_.rotation_ = {t.q[0], t.q[1], t.q[2], t.q[3]};
  }
  return out;
}

enum class Topic { Tf, TfStatic };

// @p transforms as one message of @p topic; the frames it gives (none from /tf_static).
std::vector<ros2::BodyFrame> take(ros2::TfBodies& bodies, std::vector<Transform> transforms,
                                  std::vector<std::string>& problems, Topic topic = Topic::Tf,
                                  const ros2::BodyFilter& wanted = ros2::BodyFilter()) {
  std::vector<geometry_msgs_msg_dds__TransformStamped_> w = wire(transforms);
  tf2_msgs_msg_dds__TFMessage_ m;
  m.transforms_ = {static_cast<uint32_t>(w.size()), static_cast<uint32_t>(w.size()), w.data(), false};
  if (topic == Topic::TfStatic) {
    bodies.takeStatic(m, problems);
    return {};
  }
  return bodies.take(m, problems, wanted);
}

// Body "ab"'s root in the camera's frame and its waist.
std::vector<Transform> rootOfAb() {
  return {{"body_ab", "camera_link", {0, 0, 0}, {0, 0, 0, 1}},
          {"waist_ab", "body_ab", {0, 0, 0}, {0, 0, 0, 1}}};
}

void expectAt(const skeleton::Skeleton& s, Joint j, double x, double y, double z) {
  ASSERT_TRUE(s.has(j)) << skeleton::jointName(j);
  EXPECT_NEAR(s[j].position.x, x, 1e-12) << skeleton::jointName(j);
  EXPECT_NEAR(s[j].position.y, y, 1e-12) << skeleton::jointName(j);
  EXPECT_NEAR(s[j].position.z, z, 1e-12) << skeleton::jointName(j);
}

TEST(TfBodies, ChainsComposeWithTheirRotationsIntoHammersAxes) {
  const double s = std::sqrt(0.5);
  ros2::TfBodies bodies;
  std::vector<std::string> problems;
  // torso 1 m above the body, turned 90° about z (its x is the body's y);
  // l_shoulder 0.2 m along the torso's x, i.e. 0.2 m to the body's left.
  const auto frames = take(bodies,
                           {{"body_ab", "camera_link", {5, 5, 5}, {0, 0, 0, 1}},
                            {"waist_ab", "body_ab", {0, 0, 0}, {0, 0, 0, 1}},
                            {"torso_ab", "waist_ab", {0, 0, 1}, {0, 0, s, s}},
                            {"l_y_shoulder_ab", "torso_ab", {0.2, 0, 0}, {0, 0, 0, 1}},
                            {"l_shoulder_ab", "l_y_shoulder_ab", {0, 0, 0}, {0, 0, 0, 1}},
                            {"l_elbow_ab", "l_shoulder_ab", {0, 0, -0.3}, {0, 0, 0, 1}}},
                           problems);
  EXPECT_TRUE(problems.empty());
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(frames[0].body, "ab");
  EXPECT_DOUBLE_EQ(frames[0].frame.time, 10.0);
  // Body frame (x forward, y left, z up) → HAMMER (−y, z, −x).
  expectAt(frames[0].frame, Joint::HipCenter, 0, 0, 0);
  expectAt(frames[0].frame, Joint::ShoulderCenter, 0, 1, 0);
  expectAt(frames[0].frame, Joint::LeftShoulder, -0.2, 1, 0);
  expectAt(frames[0].frame, Joint::LeftElbow, -0.2, 0.7, 0);
  EXPECT_FALSE(frames[0].frame.has(Joint::Head));
}

TEST(TfBodies, LaterMessagesUseTheFramesAlreadyReceived) {
  ros2::TfBodies bodies;
  std::vector<std::string> problems;
  take(bodies, rootOfAb(), problems);
  // A head whose parent chain is not complete yet is untracked; once it is, it is there.
  auto f = take(bodies, {{"head_ab", "p_head_ab", {0, 0, 0.2}, {0, 0, 0, 1}}}, problems);
  ASSERT_EQ(f.size(), 1u);
  EXPECT_FALSE(f[0].frame.has(Joint::Head));
  f = take(bodies,
           {{"torso_ab", "waist_ab", {0, 0, 1}, {0, 0, 0, 1}},
            {"p_head_ab", "torso_ab", {0, 0, 0.1}, {0, 0, 0, 1}},
            {"head_cd", "body_cd", {0, 0, 0}, {0, 0, 0, 1}}},
           problems);
  ASSERT_EQ(f.size(), 2u);
  expectAt(f[0].frame, Joint::Head, 0, 1.3, 0);
  EXPECT_EQ(f[1].body, "cd");
  // A position in the body's frame needs the chain up to body_cd, not body_cd's own pose.
  expectAt(f[1].frame, Joint::Head, 0, 0, 0);
  EXPECT_TRUE(problems.empty());
}

TEST(TfBodies, ABodyTheFilterRefusesGetsNoFrameButItsChainsAreKept) {
  ros2::TfBodies bodies;
  std::vector<std::string> problems;
  const ros2::BodyFilter notAb = [](const std::string& body) { return body != "ab"; };
  // Another member's body: no frame, but its transforms are remembered ...
  auto f = take(bodies,
                {{"waist_ab", "body_ab", {0, 0, 0}, {0, 0, 0, 1}},
                 {"torso_ab", "waist_ab", {0, 0, 1}, {0, 0, 0, 1}},
                 {"head_cd", "body_cd", {0, 0, 0}, {0, 0, 0, 1}}},
                problems, Topic::Tf, notAb);
  ASSERT_EQ(f.size(), 1u);
  EXPECT_EQ(f[0].body, "cd");
  // ... so that when it is wanted (it moved here), its first frame has the whole chain.
  f = take(bodies, {{"head_ab", "torso_ab", {0, 0, 0.3}, {0, 0, 0, 1}}}, problems);
  ASSERT_EQ(f.size(), 1u);
  expectAt(f[0].frame, Joint::ShoulderCenter, 0, 1, 0);
  expectAt(f[0].frame, Joint::Head, 0, 1.3, 0);
  EXPECT_TRUE(problems.empty());
}

TEST(TfBodies, FixedJointsFromTfStaticJoinTheChainsWithoutAFrameOfTheirOwn) {
  ros2::TfBodies bodies;
  std::vector<std::string> problems;
  // robot_state_publisher: the fixed joints (torso on the waist, wrist on the elbow) once on /tf_static ...
  EXPECT_TRUE(take(bodies,
                   {{"torso_ab", "waist_ab", {0, 0, 0.5}, {0, 0, 0, 1}},
                    {"l_wrist_ab", "l_elbow_ab", {0, 0, -0.25}, {0, 0, 0, 1}}},
                   problems, Topic::TfStatic)
                  .empty());
  // ... the moving ones on /tf; the elbow bent 90° about y: the forearm points forward (x).
  const double s = std::sqrt(0.5);
  const auto f = take(bodies,
                      {{"waist_ab", "body_ab", {0, 0, 0}, {0, 0, 0, 1}},
                       {"l_y_shoulder_ab", "torso_ab", {0, 0.2, 0}, {0, 0, 0, 1}},
                       {"l_p_shoulder_ab", "l_y_shoulder_ab", {0, 0, 0}, {0, 0, 0, 1}},
                       {"l_shoulder_ab", "l_p_shoulder_ab", {0, 0, 0}, {0, 0, 0, 1}},
                       {"l_elbow_ab", "l_shoulder_ab", {0, 0, -0.3}, {0, -s, 0, s}}},
                      problems);
  EXPECT_TRUE(problems.empty());
  ASSERT_EQ(f.size(), 1u);
  expectAt(f[0].frame, Joint::ShoulderCenter, 0, 0.5, 0);
  expectAt(f[0].frame, Joint::LeftElbow, -0.2, 0.2, 0);
  // (0, 0, −0.25) turned −90° about y is (0.25, 0, 0) in the body: forward, i.e. HAMMER's −z.
  expectAt(f[0].frame, Joint::LeftWrist, -0.2, 0.2, -0.25);
}

TEST(TfBodies, TheBodysOwnPoseAloneStartsNoFrame) {
  ros2::TfBodies bodies;
  std::vector<std::string> problems;
  take(bodies, rootOfAb(), problems);
  // hri_fullbody sends body_<id> apart from robot_state_publisher's joints: it moves nothing in the body.
  EXPECT_TRUE(take(bodies, {{"body_ab", "camera_link", {1, 0, 0}, {0, 0, 0, 1}}}, problems).empty());
  // A link of the model without a HAMMER joint (a shoulder's yaw) does touch its body.
  const auto f = take(bodies, {{"l_y_shoulder_ab", "torso_ab", {0, 0.2, 0}, {0, 0, 0, 1}}}, problems);
  ASSERT_EQ(f.size(), 1u);
  EXPECT_EQ(f[0].body, "ab");
  EXPECT_TRUE(problems.empty());
}

TEST(TfBodies, BadTransformsAreReportedAndLeftOut) {
  ros2::TfBodies bodies;
  std::vector<std::string> problems;
  Transform stamp{"head_ab", "body_ab", {0, 0, 0}, {0, 0, 0, 1}};
  stamp.nanosec = 1000000000u;
  const auto f = take(bodies,
                      {stamp,
                       {"l_elbow_ab", "body_ab", {NAN, 0, 0}, {0, 0, 0, 1}},
                       {"r_elbow_ab", "body_ab", {1000, 0, 0}, {0, 0, 0, 1}},
                       {"l_wrist_ab", "body_ab", {0, 0, 0}, {0, 0, 0, 0}}},
                      problems);
  EXPECT_TRUE(f.empty());
  ASSERT_EQ(problems.size(), 4u);
  EXPECT_NE(problems[0].find("(head_ab)"), std::string::npos);
  EXPECT_NE(problems[3].find("without a rotation"), std::string::npos);
}

TEST(TfBodies, FrameNamesGiveJointAndBody) {
  Joint j;
  std::string body;
  ASSERT_TRUE(ros2::TfBodies::jointOf("l_elbow_bdy_1", j, body));
  EXPECT_EQ(j, Joint::LeftElbow);
  EXPECT_EQ(body, "bdy_1");
  ASSERT_TRUE(ros2::TfBodies::jointOf("r_hand_x", j, body));
  EXPECT_EQ(j, Joint::RightHand);
  EXPECT_FALSE(ros2::TfBodies::jointOf("l_y_shoulder_x", j, body));
  EXPECT_FALSE(ros2::TfBodies::jointOf("head_", j, body));
  ASSERT_TRUE(ros2::TfBodies::bodyOf("r_p_hip_bdy_1", body));
  EXPECT_EQ(body, "bdy_1");
  EXPECT_FALSE(ros2::TfBodies::bodyOf("body_bdy_1", body));
  EXPECT_FALSE(ros2::TfBodies::bodyOf("face_bdy_1", body));
}

}  // namespace
