#pragma once

/** @file
 * State acquisition from a skeleton: the six arm angles of the paper
 * (Sarabia, Ros, Demiris 2011, section IV-A).
 *
 * Per arm, in radians:
 * - arm–shoulder: angle at the shoulder between the upper arm
 *   (shoulder → elbow) and the shoulder line pointing outward
 *   (shoulder_center → shoulder; if shoulder_center is untracked, other
 *   shoulder → shoulder). 0 = arm straight out to the side, π/2 = arm
 *   hanging down, forward or straight up.
 * - arm–hip: angle between the upper arm and the trunk pointing down
 *   (shoulder → hip of the same side; if that hip is untracked,
 *   shoulder_center → hip_center, then shoulder_center → spine, then
 *   head → shoulder_center).
 *   0 = arm hanging down, π/2 = arm out to the side or forward, π = arm up.
 * - elbow: angle at the elbow between elbow → shoulder and elbow → hand
 *   (the wrist when the hand is untracked). π = straight arm.
 *
 * Works for both layouts: NITE 15 joints (no wrists) and Kinect SDK 20.
 */

#include <hammer/aspect_key.hpp>
#include <hammer/detail/dictionary.hpp>
#include <hammer/skeleton/skeleton.hpp>
#include <hammer/state.hpp>

namespace HAMMER {
namespace skeleton {

/** The six arm angles, radians in [0, π]. */
struct ArmAngles {
  double leftArmShoulder = 0;
  double leftArmHip = 0;
  double leftElbow = 0;
  double rightArmShoulder = 0;
  double rightArmHip = 0;
  double rightElbow = 0;
};

/**
 * The arm angles of @p frame.
 * @throws MissingJointError (a HAMMER::Error) naming the joint when an angle
 *   cannot be computed: a shoulder or an elbow untracked, neither hand nor
 *   wrist, no reference for the shoulder line or the trunk, or two joints
 *   an angle needs at the same position
 */
ArmAngles computeArmAngles(const Skeleton& frame);

/** Aspect names, stable: the State produced by putArmAngles() uses exactly these. */
constexpr const char* kLeftArmShoulder = "left_arm_shoulder";
constexpr const char* kLeftArmHip = "left_arm_hip";
constexpr const char* kLeftElbow = "left_elbow";
constexpr const char* kRightArmShoulder = "right_arm_shoulder";
constexpr const char* kRightArmHip = "right_arm_hip";
constexpr const char* kRightElbow = "right_elbow";

/** Keys of the aspect names above (interned once). */
const AspectKey& leftArmShoulderKey();
const AspectKey& leftArmHipKey();
const AspectKey& leftElbowKey();
const AspectKey& rightArmShoulderKey();
const AspectKey& rightArmHipKey();
const AspectKey& rightElbowKey();

/**
 * The six aspect names in this order: left_arm_shoulder, left_arm_hip,
 * left_elbow, right_arm_shoulder, right_arm_hip, right_elbow.
 */
const StringVector& armAngleAspects();

/** Stores the six angles in @p state as double aspects (replacing earlier values). */
void putArmAngles(State& state, const ArmAngles& angles);

/** Reads the six angles back from @p state. @throws MissingAspectError, AspectTypeError */
ArmAngles getArmAngles(const State& state);

/**
 * A new State holding the six angles of @p frame.
 * @throws MissingJointError as computeArmAngles()
 */
State::Ptr armAngleState(const Skeleton& frame);

}  // namespace skeleton
}  // namespace HAMMER
