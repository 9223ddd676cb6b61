// The bridge's conversions, without any network: Azure Kinect markers and
// hammer_msgs/Skeleton into skeleton frames, ROS names and times.

#include <cmath>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "bridge.hpp"
#include "dds.hpp"
#include "markers.hpp"
#include "messages.hpp"

#include "hammer_msgs/msg/dds_/Skeleton_.h"
#include "visualization_msgs/msg/dds_/MarkerArray_.h"

namespace {

using HAMMER::ros2::BodyFrame;
using HAMMER::ros2::BodyIds;
using HAMMER::skeleton::Joint;

// MarkerArray C structs that own their storage.
struct Markers {
  std::vector<visualization_msgs_msg_dds__Marker_> markers;
  std::string frameId = "depth_camera_link";

  void add(int id, double x, double y, double z, int32_t sec = 12, uint32_t nanosec = 500000000u,
           int action = 0) {
    visualization_msgs_msg_dds__Marker_ m;
    std::memset(&m, 0, sizeof m);
    m.header_.stamp_.sec_ = sec;
    m.header_.stamp_.nanosec_ = nanosec;
    m.header_.frame_id_ = &frameId[0];
    m.id_ = id;
    m.type_ = 2;
    m.action_ = action;
    m.pose_.position_.x_ = x;
    m.pose_.position_.y_ = y;
    m.pose_.position_.z_ = z;
    markers.push_back(m);
  }
  visualization_msgs_msg_dds__MarkerArray_ message() {
    visualization_msgs_msg_dds__MarkerArray_ a;
    a.markers_ = {static_cast<uint32_t>(markers.size()), static_cast<uint32_t>(markers.size()),
                  markers.data(), false};
    return a;
  }
};

TEST(Ros2Markers, AzureKinectTableMapsEveryHammerJointOnce) {
  const auto& table = HAMMER::ros2::azureKinectJoints();
  std::vector<int> seen(HAMMER::skeleton::kJointCount, 0);
  for (const auto& j : table) {
    if (j.mapped) ++seen[HAMMER::skeleton::jointIndex(j.joint)];
  }
  for (std::size_t i = 0; i < seen.size(); ++i) EXPECT_EQ(seen[i], 1) << "joint " << i;
  EXPECT_STREQ(table[6].name, "ELBOW_LEFT");
  EXPECT_EQ(table[6].joint, Joint::LeftElbow);
  EXPECT_EQ(table[3].joint, Joint::ShoulderCenter);
  EXPECT_EQ(table[26].joint, Joint::Head);
  EXPECT_FALSE(table[9].mapped);  // HANDTIP_LEFT
}

TEST(Ros2Markers, BodiesJointsAndFrameOfAnAzureKinectMarkerArray) {
  Markers m;
  m.add(1 * 100 + 5, 0.2, -0.5, 2.0);               // body 1 SHOULDER_LEFT
  m.add(1 * 100 + 6, 0.3, -0.3, 2.1);               // body 1 ELBOW_LEFT
  m.add(1 * 100 + 9, 0.4, -0.2, 2.2);               // body 1 HANDTIP_LEFT: no HAMMER joint
  m.add(4 * 100 + 26, -0.1, -0.8, 3.0);             // body 4 HEAD
  m.add(4 * 100 + 26, 0, 0, 0, 12, 500000000u, 3);  // DELETEALL: ignored
  std::vector<std::string> problems;
  auto msg = m.message();
  const std::vector<BodyFrame> frames = HAMMER::ros2::framesFromMarkers(msg, problems);
  EXPECT_TRUE(problems.empty());
  ASSERT_EQ(frames.size(), 2u);
  EXPECT_EQ(frames[0].body, "1");
  EXPECT_EQ(frames[0].frameId, "depth_camera_link");
  EXPECT_DOUBLE_EQ(frames[0].frame.time, 12.5);
  EXPECT_EQ(frames[0].frame.trackedCount(), 2u);
  // Depth camera (x right, y down, z forward) to HAMMER (x left, y up, z forward).
  EXPECT_EQ(frames[0].frame[Joint::LeftShoulder].position, HAMMER::skeleton::Vector3(-0.2, 0.5, 2.0));
  EXPECT_EQ(frames[0].frame[Joint::LeftElbow].position, HAMMER::skeleton::Vector3(-0.3, 0.3, 2.1));
  EXPECT_EQ(frames[1].body, "4");
  EXPECT_EQ(frames[1].frame.trackedCount(), 1u);
  EXPECT_EQ(frames[1].frame[Joint::Head].position, HAMMER::skeleton::Vector3(0.1, 0.8, 3.0));
}

TEST(Ros2Markers, BadMarkersAreReportedAndTheRestIsUsed) {
  Markers m;
  m.add(205, std::numeric_limits<double>::quiet_NaN(), 0, 2);  // NaN
  m.add(206, 0.1, 0.1, 1e6);                                   // out of range
  m.add(240, 0.1, 0.1, 2);                                     // joint index 40
  m.add(-3, 0.1, 0.1, 2);                                      // negative id
  m.add(212, 0.1, 0.1, 2);                                     // fine
  m.add(212, 0.2, 0.1, 2);                                     // duplicate
  m.add(305, 0.1, 0.1, 2, 1, 2000000000u);                     // bad stamp: body 3 skipped
  m.add(306, 0.1, 0.1, 2, 1, 0);                               // body 3 still skipped
  std::vector<std::string> problems;
  auto msg = m.message();
  const std::vector<BodyFrame> frames = HAMMER::ros2::framesFromMarkers(msg, problems);
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(frames[0].body, "2");
  EXPECT_EQ(frames[0].frame.trackedCount(), 1u);
  EXPECT_EQ(frames[0].frame[Joint::RightShoulder].position.x, -0.2);  // the later marker
  ASSERT_EQ(problems.size(), 6u);
  EXPECT_NE(problems[0].find("SHOULDER_LEFT: position (nan"), std::string::npos) << problems[0];
  EXPECT_NE(problems[1].find("out of range"), std::string::npos) << problems[1];
  EXPECT_NE(problems[2].find("joint index 40 is not an Azure Kinect joint"), std::string::npos)
      << problems[2];
  EXPECT_NE(problems[3].find("negative id"), std::string::npos) << problems[3];
  EXPECT_NE(problems[4].find("duplicate joint"), std::string::npos) << problems[4];
  EXPECT_NE(problems[5].find("nanosec 2000000000"), std::string::npos) << problems[5];
}

TEST(Ros2Markers, HammerSkeletonMessage) {
  std::string body = "bdy_a1";
  std::string frame = "camera";
  std::vector<std::string> names = {"left_shoulder", "neck", "tail", "right_hand"};
  std::vector<char*> namePointers;
  for (std::string& n : names) namePointers.push_back(&n[0]);
  std::vector<geometry_msgs_msg_dds__Point_> points = {{0.1, 0.2, 2}, {0, 0.4, 2}, {1, 1, 1}, {0.5, 0.5, 2}};
  std::vector<bool> trackedValues = {true, true, true, false};
  bool tracked[4] = {true, true, true, false};
  hammer_msgs_msg_dds__Skeleton_ s;
  s.header_.stamp_ = {3, 250000000u};
  s.header_.frame_id_ = &frame[0];
  s.body_id_ = &body[0];
  s.joint_names_ = {4, 4, namePointers.data(), false};
  s.positions_ = {4, 4, points.data(), false};
  s.tracked_ = {4, 4, tracked, false};
  std::vector<std::string> problems;
  std::vector<BodyFrame> frames = HAMMER::ros2::framesFromSkeleton(s, problems);
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(frames[0].body, "bdy_a1");
  EXPECT_DOUBLE_EQ(frames[0].frame.time, 3.25);
  EXPECT_EQ(frames[0].frame.trackedCount(), 2u);
  EXPECT_EQ(frames[0].frame[Joint::LeftShoulder].position, HAMMER::skeleton::Vector3(0.1, 0.2, 2));
  EXPECT_TRUE(frames[0].frame.has(Joint::ShoulderCenter));
  EXPECT_FALSE(frames[0].frame.has(Joint::RightHand));
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_NE(problems[0].find("unknown joint name \"tail\""), std::string::npos);

  s.tracked_._length = 3;  // sequences of different lengths: the whole message is unusable
  problems.clear();
  EXPECT_TRUE(HAMMER::ros2::framesFromSkeleton(s, problems).empty());
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_NE(problems[0].find("4 joint names, 4 positions and 3 tracked flags"), std::string::npos);
}

TEST(Ros2Names, TopicsFollowRos2sMapping) {
  EXPECT_EQ(HAMMER::ros2::ddsTopicName("/hammer/events"), "rt/hammer/events");
  EXPECT_EQ(HAMMER::ros2::ddsTopicName("body_tracking_data"), "rt/body_tracking_data");
  EXPECT_THROW(HAMMER::ros2::ddsTopicName(""), HAMMER::UsageError);
  EXPECT_THROW(HAMMER::ros2::ddsTopicName("/a//b"), HAMMER::UsageError);
  EXPECT_THROW(HAMMER::ros2::ddsTopicName("/a/b/"), HAMMER::UsageError);
  EXPECT_THROW(HAMMER::ros2::ddsTopicName("/a-b"), HAMMER::UsageError);
}

TEST(Ros2Names, TimesOfARecordingSurviveTheRoundTrip) {
  // Every time of the shipped recording has six decimals; ROS time keeps it exactly.
  for (int frame = 0; frame < 100000; frame += 7) {
    char text[32];
    std::snprintf(text, sizeof text, "%.6f", frame / 30.0);
    const double t = std::strtod(text, nullptr);
    const HAMMER::ros2::RosTime ros = HAMMER::ros2::rosTime(t);
    double back = 0;
    ASSERT_TRUE(HAMMER::ros2::secondsOf(ros.sec, ros.nanosec, back));
    ASSERT_EQ(back, t) << text;
  }
  EXPECT_EQ(HAMMER::ros2::rosTime(-1).sec, 0);
  EXPECT_EQ(HAMMER::ros2::rosTime(1.9999999999).sec, 2);
  EXPECT_EQ(HAMMER::ros2::rosTime(1.9999999999).nanosec, 0u);
}

TEST(Ros2Names, BodyIds) {
  BodyIds ids;
  EXPECT_EQ(ids.toHammer("3"), 3);
  const std::int64_t a = ids.toHammer("bdy_a1");
  EXPECT_GE(a, std::int64_t(1) << 40);
  EXPECT_EQ(ids.toHammer("bdy_a1"), a);
  EXPECT_NE(ids.toHammer("007"), 7);  // would not round-trip
  EXPECT_EQ(ids.toRos(a), "bdy_a1");
  EXPECT_EQ(ids.toRos(3), "3");
  EXPECT_EQ(ids.toRos(12), "12");
}

}  // namespace
