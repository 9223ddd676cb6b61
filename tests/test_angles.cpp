// Tests of the arm angles (paper IV-A) on hand-built skeletons with known
// angles, in both joint layouts, with every fallback and every error; and
// on MSRC-12 action points when the data set is present.

#include <hammer/skeleton/angles.hpp>
#include <hammer/skeleton/readers.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <string>

namespace HAMMER {
namespace skeleton {
namespace {

const double kPi = std::acos(-1.0);
const double kTol = 1e-12;

// A synthetic person facing the sensor at z = 2.5 m (person's left = smaller
// x), hips straight below the shoulders, both arms hanging.
Skeleton standing() {
  Skeleton s;
  s.set(Joint::Head, {0, 0.65, 2.5});
  s.set(Joint::ShoulderCenter, {0, 0.45, 2.5});
  s.set(Joint::Spine, {0, 0.15, 2.5});
  s.set(Joint::HipCenter, {0, -0.05, 2.5});
  s.set(Joint::LeftShoulder, {-0.18, 0.45, 2.5});
  s.set(Joint::RightShoulder, {0.18, 0.45, 2.5});
  s.set(Joint::LeftHip, {-0.18, -0.05, 2.5});
  s.set(Joint::RightHip, {0.18, -0.05, 2.5});
  s.set(Joint::LeftKnee, {-0.1, -0.5, 2.5});
  s.set(Joint::RightKnee, {0.1, -0.5, 2.5});
  s.set(Joint::LeftAnkle, {-0.1, -0.9, 2.5});
  s.set(Joint::RightAnkle, {0.1, -0.9, 2.5});
  s.set(Joint::LeftFoot, {-0.1, -0.95, 2.45});
  s.set(Joint::RightFoot, {0.1, -0.95, 2.45});
  for (const bool left : {true, false}) {
    const Vector3 sh = s[left ? Joint::LeftShoulder : Joint::RightShoulder].position;
    s.set(left ? Joint::LeftElbow : Joint::RightElbow, sh + Vector3(0, -0.28, 0));
    s.set(left ? Joint::LeftWrist : Joint::RightWrist, sh + Vector3(0, -0.53, 0));
    s.set(left ? Joint::LeftHand : Joint::RightHand, sh + Vector3(0, -0.61, 0));
  }
  return s;
}

// Places the left arm: upper arm along @p upper, forearm along @p fore (unit
// directions in the camera frame; "out" for the left arm is -x).
void placeLeftArm(Skeleton& s, const Vector3& upper, const Vector3& fore) {
  const Vector3 sh = s[Joint::LeftShoulder].position;
  const Vector3 e = sh + upper.normalized() * 0.28;
  s.set(Joint::LeftElbow, e);
  s.set(Joint::LeftWrist, e + fore.normalized() * 0.25);
  s.set(Joint::LeftHand, e + fore.normalized() * 0.33);
}

// The same arm pose on the right side: mirrored in x about the body's midline.
void mirrorLeftToRight(Skeleton& s) {
  const std::pair<Joint, Joint> pairs[] = {{Joint::LeftElbow, Joint::RightElbow},
                                           {Joint::LeftWrist, Joint::RightWrist},
                                           {Joint::LeftHand, Joint::RightHand}};
  for (const auto& p : pairs) {
    const Vector3 v = s[p.first].position;
    s.set(p.second, Vector3(-v.x, v.y, v.z));
  }
}

Skeleton withoutJoints(Skeleton s, std::initializer_list<Joint> joints) {
  for (const Joint j : joints) s[j].tracked = false;
  return s;
}

// Keeps only the 15 NITE joints.
Skeleton niteOnly(const Skeleton& s) {
  Skeleton n;
  n.time = s.time;
  for (const Joint j : niteJoints()) n[j] = s[j];
  return n;
}

void expectAngles(const ArmAngles& a, double armShoulder, double armHip, double elbow) {
  EXPECT_NEAR(a.leftArmShoulder, armShoulder, kTol);
  EXPECT_NEAR(a.leftArmHip, armHip, kTol);
  EXPECT_NEAR(a.leftElbow, elbow, kTol);
}

void expectSame(const ArmAngles& a, const ArmAngles& b, double tol = kTol) {
  EXPECT_NEAR(a.leftArmShoulder, b.leftArmShoulder, tol);
  EXPECT_NEAR(a.leftArmHip, b.leftArmHip, tol);
  EXPECT_NEAR(a.leftElbow, b.leftElbow, tol);
  EXPECT_NEAR(a.rightArmShoulder, b.rightArmShoulder, tol);
  EXPECT_NEAR(a.rightArmHip, b.rightArmHip, tol);
  EXPECT_NEAR(a.rightElbow, b.rightElbow, tol);
}

TEST(ArmAngles, ArmHangingDown) {
  const ArmAngles a = computeArmAngles(standing());
  expectAngles(a, kPi / 2, 0, kPi);
  EXPECT_NEAR(a.rightArmShoulder, kPi / 2, kTol);
  EXPECT_NEAR(a.rightArmHip, 0, kTol);
  EXPECT_NEAR(a.rightElbow, kPi, kTol);
}

TEST(ArmAngles, ArmStraightOutSideways) {
  Skeleton s = standing();
  placeLeftArm(s, {-1, 0, 0}, {-1, 0, 0});
  expectAngles(computeArmAngles(s), 0, kPi / 2, kPi);
}

TEST(ArmAngles, ArmForwardAndArmUp) {
  Skeleton s = standing();
  placeLeftArm(s, {0, 0, -1}, {0, 0, -1});  // towards the sensor
  expectAngles(computeArmAngles(s), kPi / 2, kPi / 2, kPi);
  placeLeftArm(s, {0, 1, 0}, {0, 1, 0});
  expectAngles(computeArmAngles(s), kPi / 2, kPi, kPi);
  placeLeftArm(s, {-1, 1, 0}, {-1, 1, 0});  // raised 45° out to the side
  expectAngles(computeArmAngles(s), kPi / 4, 3 * kPi / 4, kPi);
}

TEST(ArmAngles, ForearmBentNinetyDegrees) {
  Skeleton s = standing();
  placeLeftArm(s, {-1, 0, 0}, {0, 1, 0});  // upper arm out, forearm up
  expectAngles(computeArmAngles(s), 0, kPi / 2, kPi / 2);
  placeLeftArm(s, {0, -1, 0}, {0, 0, -1});  // upper arm down, forearm forward
  expectAngles(computeArmAngles(s), kPi / 2, 0, kPi / 2);
}

TEST(ArmAngles, HandToHead) {
  Skeleton s = standing();
  // Elbow out and up, hand beside the head (as in the "goggles" gesture).
  s.set(Joint::LeftElbow, {-0.38, 0.60, 2.5});
  s.set(Joint::LeftWrist, {-0.12, 0.64, 2.46});
  s.set(Joint::LeftHand, {-0.08, 0.65, 2.45});
  const ArmAngles a = computeArmAngles(s);
  const Vector3 toShoulder = Vector3(-0.18, 0.45, 2.5) - Vector3(-0.38, 0.60, 2.5);
  const Vector3 toHand = Vector3(-0.08, 0.65, 2.45) - Vector3(-0.38, 0.60, 2.5);
  EXPECT_NEAR(a.leftElbow, std::acos(toShoulder.dot(toHand) / (toShoulder.norm() * toHand.norm())), 1e-12);
  EXPECT_LT(a.leftElbow, kPi / 3);  // sharply bent
  const Vector3 upper = Vector3(-0.2, 0.15, 0);
  EXPECT_NEAR(a.leftArmShoulder, std::atan2(0.15, 0.2), 1e-12);  // above the shoulder line
  EXPECT_NEAR(a.leftArmHip, kPi / 2 + std::atan2(0.15, 0.2), 1e-12);
  EXPECT_NEAR(upper.norm(), 0.25, 1e-12);
}

TEST(ArmAngles, RightArmIsTheMirrorOfTheLeft) {
  const Vector3 poses[][2] = {
      {{-1, 0, 0}, {0, 1, 0}}, {{-1, -1, -0.5}, {0.3, 0.2, -1}}, {{0.2, 1, 0.1}, {-1, 0.1, 0.2}}};
  for (const auto& pose : poses) {
    Skeleton s = standing();
    placeLeftArm(s, pose[0], pose[1]);
    mirrorLeftToRight(s);
    const ArmAngles a = computeArmAngles(s);
    EXPECT_NEAR(a.rightArmShoulder, a.leftArmShoulder, kTol);
    EXPECT_NEAR(a.rightArmHip, a.leftArmHip, kTol);
    EXPECT_NEAR(a.rightElbow, a.leftElbow, kTol);
  }
}

TEST(ArmAngles, SameAnglesFromNiteAndKinectSdkLayouts) {
  const Vector3 poses[][2] = {
      {{0, -1, 0}, {0, -1, 0}}, {{-1, 0, 0}, {0, 1, 0}}, {{-0.4, 0.3, -1}, {0.5, 0.5, -0.2}}};
  for (const auto& pose : poses) {
    Skeleton sdk = standing();
    placeLeftArm(sdk, pose[0], pose[1]);
    const Skeleton nite = niteOnly(sdk);
    ASSERT_FALSE(nite.has(Joint::LeftWrist));
    ASSERT_FALSE(nite.has(Joint::HipCenter));
    expectSame(computeArmAngles(nite), computeArmAngles(sdk));
  }
}

TEST(ArmAngles, Fallbacks) {
  Skeleton s = standing();
  placeLeftArm(s, {-0.4, 0.3, -1}, {0.5, 0.5, -0.2});
  const ArmAngles full = computeArmAngles(s);
  // Wrist for a missing hand (wrist, hand and elbow are collinear here).
  expectSame(computeArmAngles(withoutJoints(s, {Joint::LeftHand, Joint::RightHand})), full);
  // The other shoulder for a missing shoulder centre (shoulders are level).
  expectSame(computeArmAngles(withoutJoints(s, {Joint::ShoulderCenter})), full);
  // shoulder_center -> hip_center, then -> spine, for a missing hip (hips are
  // straight below the shoulders, so the trunk direction is the same).
  expectSame(computeArmAngles(withoutJoints(s, {Joint::LeftHip, Joint::RightHip})), full);
  expectSame(computeArmAngles(withoutJoints(s, {Joint::LeftHip, Joint::RightHip, Joint::HipCenter})), full);
  // Head above the shoulder centre: head -> shoulder_center as the trunk.
  expectSame(
      computeArmAngles(withoutJoints(s, {Joint::LeftHip, Joint::RightHip, Joint::HipCenter, Joint::Spine})),
      full);
}

TEST(ArmAngles, RealisticNarrowHipsGiveSmallArmHipWhenHanging) {
  Skeleton s = standing();
  s.set(Joint::LeftHip, {-0.1, -0.05, 2.5});
  s.set(Joint::RightHip, {0.1, -0.05, 2.5});
  const ArmAngles a = computeArmAngles(s);
  EXPECT_NEAR(a.leftArmHip, std::atan2(0.08, 0.5), kTol);  // about 9 degrees
  EXPECT_NEAR(a.rightArmHip, std::atan2(0.08, 0.5), kTol);
}

void expectMissing(const Skeleton& s, Joint expected) {
  try {
    computeArmAngles(s);
    ADD_FAILURE() << "no exception for " << jointName(expected);
  } catch (const MissingJointError& e) {
    EXPECT_EQ(e.joint(), expected) << e.what();
    EXPECT_NE(std::string(e.what()).find(jointName(expected)), std::string::npos) << e.what();
  }
}

TEST(ArmAngles, ErrorsNameTheJoint) {
  const Skeleton s = standing();
  expectMissing(withoutJoints(s, {Joint::LeftShoulder}), Joint::LeftShoulder);
  expectMissing(withoutJoints(s, {Joint::RightElbow}), Joint::RightElbow);
  expectMissing(withoutJoints(s, {Joint::LeftHand, Joint::LeftWrist}), Joint::LeftHand);
  expectMissing(withoutJoints(s, {Joint::ShoulderCenter, Joint::RightShoulder}), Joint::ShoulderCenter);
  expectMissing(withoutJoints(s, {Joint::LeftHip, Joint::HipCenter, Joint::Spine, Joint::Head}),
                Joint::LeftHip);
  Skeleton coincident = s;
  coincident.set(Joint::RightElbow, coincident[Joint::RightShoulder].position);
  expectMissing(coincident, Joint::RightElbow);
  EXPECT_THROW(computeArmAngles(Skeleton()), Error);
}

TEST(ArmAngleState, AspectNamesKeysAndValues) {
  EXPECT_EQ(armAngleAspects(), (StringVector{"left_arm_shoulder", "left_arm_hip", "left_elbow",
                                             "right_arm_shoulder", "right_arm_hip", "right_elbow"}));
  EXPECT_EQ(leftArmShoulderKey().name(), "left_arm_shoulder");
  EXPECT_EQ(leftArmHipKey().name(), "left_arm_hip");
  EXPECT_EQ(leftElbowKey().name(), "left_elbow");
  EXPECT_EQ(rightArmShoulderKey().name(), "right_arm_shoulder");
  EXPECT_EQ(rightArmHipKey().name(), "right_arm_hip");
  EXPECT_EQ(rightElbowKey().name(), "right_elbow");
  EXPECT_EQ(leftElbowKey(), AspectKey(kLeftElbow));

  Skeleton s = standing();
  placeLeftArm(s, {-1, 0, 0}, {0, 1, 0});
  const State::Ptr state = armAngleState(s);
  EXPECT_EQ(state->names(), armAngleAspects());
  EXPECT_NEAR(state->get<double>("left_arm_shoulder"), 0, kTol);
  EXPECT_NEAR(state->get<double>(leftArmHipKey()), kPi / 2, kTol);
  EXPECT_NEAR(state->get<double>("left_elbow"), kPi / 2, kTol);
  EXPECT_NEAR(state->get<double>("right_elbow"), kPi, kTol);
  expectSame(getArmAngles(*state), computeArmAngles(s), 0);

  // putArmAngles overwrites in place and adds nothing else.
  ArmAngles zero;
  putArmAngles(*state, zero);
  EXPECT_EQ(state->size(), 6u);
  EXPECT_EQ(state->get<double>("right_arm_hip"), 0.0);
  State empty;
  EXPECT_THROW(getArmAngles(empty), MissingAspectError);
}

TEST(SharedData, LiftOutstretchedArmsRaisesBothArms) {
  // SOURCE.md: at G1 action points both hands are ~0.43 m above the
  // shoulders and ~0.47 m out to the sides: both upper arms point up and out.
  const std::string base = std::string(HAMMER_SHARED_DATA_DIR) + "/msrc12/P1_1_1_p28";
  std::vector<Tag> tags;
  try {
    tags = readTagstream(base + ".tagstream");
  } catch (const ParseError& e) {
    if (e.line() == 0) GTEST_SKIP() << "no MSRC-12 data: " << e.what();
    throw;
  }
  Msrc12Reader reader(base + ".csv");
  Skeleton f;
  std::size_t next = 0;
  ArmAngles sum;
  while (next < tags.size() && reader.next(f)) {
    if (reader.lastTimeUs() < tags[next].timeUs) continue;
    const ArmAngles a = computeArmAngles(f);
    sum.leftArmHip += a.leftArmHip;
    sum.rightArmHip += a.rightArmHip;
    sum.leftArmShoulder += a.leftArmShoulder;
    sum.rightArmShoulder += a.rightArmShoulder;
    ++next;
  }
  ASSERT_EQ(next, tags.size());
  const double n = static_cast<double>(next);
  EXPECT_GT(sum.leftArmHip / n, kPi / 2);
  EXPECT_GT(sum.rightArmHip / n, kPi / 2);
  EXPECT_LT(sum.leftArmShoulder / n, kPi / 2);
  EXPECT_LT(sum.rightArmShoulder / n, kPi / 2);
}

}  // namespace
}  // namespace skeleton
}  // namespace HAMMER
