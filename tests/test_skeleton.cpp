// Tests of skeleton.hpp: Vector3, joint names and aliases, Skeleton accessors.

#include <hammer/skeleton/skeleton.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <string>

namespace HAMMER {
namespace skeleton {
namespace {

const double kPi = std::acos(-1.0);

TEST(Vector3, Arithmetic) {
  const Vector3 a(1, 2, 3);
  const Vector3 b(-2, 0.5, 4);
  EXPECT_EQ(a + b, Vector3(-1, 2.5, 7));
  EXPECT_EQ(a - b, Vector3(3, 1.5, -1));
  EXPECT_EQ(a * 2.0, Vector3(2, 4, 6));
  EXPECT_EQ(2.0 * a, Vector3(2, 4, 6));
  EXPECT_EQ(-a, Vector3(-1, -2, -3));
  EXPECT_DOUBLE_EQ(a.dot(b), -2 + 1 + 12);
  EXPECT_EQ(Vector3(1, 0, 0).cross(Vector3(0, 1, 0)), Vector3(0, 0, 1));
  EXPECT_DOUBLE_EQ(a.cross(b).dot(a), 0.0);
  EXPECT_DOUBLE_EQ(Vector3(3, 4, 12).norm(), 13.0);
  EXPECT_DOUBLE_EQ(Vector3(3, 4, 12).normalized().norm(), 1.0);
  EXPECT_EQ(Vector3().normalized(), Vector3());
  Vector3 c = a;
  c += b;
  c -= a;
  c *= 2;
  EXPECT_EQ(c, Vector3(-4, 1, 8));
}

TEST(Vector3, AngleBetween) {
  EXPECT_DOUBLE_EQ(angleBetween(Vector3(1, 0, 0), Vector3(0, 5, 0)), kPi / 2);
  EXPECT_DOUBLE_EQ(angleBetween(Vector3(1, 0, 0), Vector3(-2, 0, 0)), kPi);
  EXPECT_DOUBLE_EQ(angleBetween(Vector3(1, 1, 0), Vector3(3, 3, 0)), 0.0);
  EXPECT_NEAR(angleBetween(Vector3(1, 0, 0), Vector3(1, 1, 0)), kPi / 4, 1e-15);
  // atan2 keeps precision for tiny angles where acos of a dot product would not.
  EXPECT_NEAR(angleBetween(Vector3(1, 0, 0), Vector3(1, 1e-9, 0)), 1e-9, 1e-20);
  EXPECT_EQ(angleBetween(Vector3(), Vector3(1, 0, 0)), 0.0);
}

TEST(Joint, NamesRoundTripForEveryJoint) {
  ASSERT_EQ(allJoints().size(), kJointCount);
  std::set<std::string> names;
  for (const Joint j : allJoints()) {
    const std::string name = jointName(j);
    names.insert(name);
    Joint back = Joint::Head;
    ASSERT_TRUE(jointFromName(name, back)) << name;
    EXPECT_EQ(back, j) << name;
  }
  EXPECT_EQ(names.size(), kJointCount);
  EXPECT_STREQ(jointName(Joint::Head), "head");
  EXPECT_STREQ(jointName(Joint::ShoulderCenter), "shoulder_center");
  EXPECT_STREQ(jointName(Joint::HipCenter), "hip_center");
  EXPECT_STREQ(jointName(Joint::LeftShoulder), "left_shoulder");
  EXPECT_STREQ(jointName(Joint::RightFoot), "right_foot");
  EXPECT_STREQ(jointName(static_cast<Joint>(99)), "unknown");
}

TEST(Joint, NiteAliasesAndUnknownNames) {
  Joint j = Joint::Head;
  ASSERT_TRUE(jointFromName("neck", j));
  EXPECT_EQ(j, Joint::ShoulderCenter);
  ASSERT_TRUE(jointFromName("torso", j));
  EXPECT_EQ(j, Joint::Spine);
  j = Joint::LeftFoot;
  EXPECT_FALSE(jointFromName("Head", j));
  EXPECT_FALSE(jointFromName("left_hand_x", j));
  EXPECT_FALSE(jointFromName("", j));
  EXPECT_EQ(j, Joint::LeftFoot);
  // The (pointer, length) form looks at exactly length bytes.
  EXPECT_TRUE(jointFromName("left_hand_x", 9, j));
  EXPECT_EQ(j, Joint::LeftHand);
}

TEST(Joint, NiteLayoutHasFifteenJointsWithoutWristsAnklesOrHipCenter) {
  const std::vector<Joint>& nite = niteJoints();
  ASSERT_EQ(nite.size(), 15u);
  const std::set<Joint> set(nite.begin(), nite.end());
  EXPECT_EQ(set.size(), 15u);
  for (const Joint absent :
       {Joint::LeftWrist, Joint::RightWrist, Joint::LeftAnkle, Joint::RightAnkle, Joint::HipCenter}) {
    EXPECT_EQ(set.count(absent), 0u) << jointName(absent);
  }
  EXPECT_EQ(set.count(Joint::ShoulderCenter), 1u);
  EXPECT_EQ(set.count(Joint::Spine), 1u);
}

TEST(Skeleton, AccessTrackingAndClear) {
  Skeleton s;
  EXPECT_EQ(s.label, -1);
  EXPECT_EQ(s.trackedCount(), 0u);
  EXPECT_FALSE(s.has(Joint::Head));
  s.set(Joint::Head, Vector3(0, 0.6, 2.5));
  s[Joint::LeftHand].position = Vector3(1, 2, 3);
  EXPECT_FALSE(s.has(Joint::LeftHand));
  s[Joint::LeftHand].tracked = true;
  EXPECT_TRUE(s.has(Joint::Head));
  EXPECT_EQ(s.trackedCount(), 2u);
  EXPECT_EQ(s.position(Joint::Head), Vector3(0, 0.6, 2.5));
  EXPECT_EQ(s.joints[jointIndex(Joint::LeftHand)].position, Vector3(1, 2, 3));
  try {
    s.position(Joint::RightElbow);
    FAIL() << "no exception";
  } catch (const MissingJointError& e) {
    EXPECT_EQ(e.joint(), Joint::RightElbow);
    EXPECT_NE(std::string(e.what()).find("right_elbow"), std::string::npos);
  }
  s.time = 3;
  s.label = 2;
  s.clear();
  EXPECT_EQ(s.time, 0.0);
  EXPECT_EQ(s.label, -1);
  EXPECT_EQ(s.trackedCount(), 0u);
}

TEST(Skeleton, MissingJointErrorIsAHammerError) {
  const Skeleton s;
  EXPECT_THROW(s.position(Joint::Spine), Error);
}

}  // namespace
}  // namespace skeleton
}  // namespace HAMMER
