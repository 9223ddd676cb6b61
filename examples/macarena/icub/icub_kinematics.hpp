#pragma once

/** @file
 * Arm kinematics and limits of the iCub humanoid (arm version 1).
 *
 * Sources:
 * - Denavit-Hartenberg parameters and joint ranges: iCub documentation,
 *   "iCub Forward Kinematics - Arms" (icub-tech-iit.github.io/documentation/
 *   icub_kinematics/icub-forward-kinematics/icub-forward-kinematics-arms/,
 *   formerly wiki.icub.org/wiki/ICubForwardKinematics), tables "left arm v1"
 *   and "right arm v1", with the root-to-link-0 rotation T_Ro0 given there.
 *   Links, from the waist: torso pitch, roll, yaw (held at 0 here), then
 *   shoulder pitch, shoulder roll, shoulder yaw, elbow, wrist pronosupination,
 *   wrist pitch, wrist yaw (held at 0). Lengths (mm): torso to shoulder
 *   143.3 up and 23.36 forward, 107.74 out to the shoulder; upper arm 152.28
 *   (with a 15 elbow offset); forearm 137.3; palm 62.5 (16 to the side).
 * - Ranges (degrees, the tables above): shoulder pitch [-95, 5], shoulder
 *   roll [0, 160.8], shoulder yaw [-37, 100], elbow [5.5, 106].
 * - Hip joints: the leg tables of the same documentation ("iCub Forward
 *   Kinematics - Legs", T_Ro0 of the left leg: 68.1 mm to the side and
 *   119.9 mm below the root).
 * - Speed limit: 100 deg/s per joint, and acceleration limit 400 deg/s^2:
 *   assumptions of this example, not documented values (the pages above
 *   give no speed limits; 100 deg/s is the arm velocity bound that
 *   third-party iCub interface code uses for the simulated robot). Both are
 *   fields of JointLimits.
 *
 * Frames: the iCub root frame (waist) is x backward, y to the robot's
 * right, z up. Functions returning a Skeleton use the body frame of
 * macarena.hpp instead (x forward, y the robot's left, z up).
 */

#include <array>
#include <cstddef>
#include <string>

#include <hammer/skeleton/angles.hpp>
#include <hammer/skeleton/skeleton.hpp>

#include "macarena/macarena.hpp"
#include "macarena/robot_arm.hpp"

namespace HAMMER {
namespace macarena {
namespace icub {

/** The four arm joints the iCub models command (joints 0-3 of an arm part). */
constexpr std::size_t kArmJoints = 4;

/** One value per arm joint, in the order shoulder pitch, shoulder roll, shoulder yaw, elbow. */
typedef std::array<double, kArmJoints> JointVector;

/** "shoulder_pitch", "shoulder_roll", "shoulder_yaw", "elbow". @throws UsageError if out of range */
const char* armJointName(std::size_t joint);

/** Position, speed and acceleration limits of the four arm joints (radians, seconds). */
struct JointLimits {
  JointVector min{};
  JointVector max{};
  JointVector maxSpeed{};         ///< rad/s, > 0
  JointVector maxAcceleration{};  ///< rad/s^2, > 0

  /** The iCub v1 values listed in the file comment (the same for both arms). */
  static JointLimits icub();

  /** @p q with every joint clamped into [min, max]. */
  JointVector clamp(const JointVector& q) const;
  /** True if every joint of @p q lies in [min, max] (within 1e-9 rad). */
  bool contains(const JointVector& q) const;
};

/**
 * Forward kinematics of one arm from the DH tables (torso and wrist joints at
 * 0). @p q in radians, not checked against the limits.
 */
ArmPoints forwardKinematics(Arm arm, const JointVector& q);

/**
 * A skeleton of the iCub (body frame, metres) with both arms at the given
 * joints: shoulder_center (between the shoulders), shoulders, elbows,
 * wrists, hands, hip_center and hips are tracked.
 */
skeleton::Skeleton robotSkeleton(const JointVector& left, const JointVector& right);

/** The six arm angles of robotSkeleton(left, right). */
skeleton::ArmAngles robotArmAngles(const JointVector& left, const JointVector& right);

/**
 * Joints that reproduce, as closely as the joint limits allow, the three
 * arm angles @p target (arm-shoulder, arm-hip, elbow) of @p arm: a
 * deterministic grid search over the joint ranges followed by a shrinking
 * coordinate search (coordinateSearch(), robot_arm.hpp), minimising
 * armFitCost(): the squared angle errors divided by the thresholds of the
 * Macarena confidence function (armThresholds()). The other arm hangs beside
 * the body.
 */
JointVector fitArmAngles(Arm arm, const std::array<double, 3>& target);

/**
 * The joint targets of @p arm for @p pose: fitArmAngles() of the reference
 * angles of the pose (macarena.hpp, referenceAngles()), computed once.
 */
const JointVector& poseJoints(Arm arm, Pose pose);

}  // namespace icub
}  // namespace macarena
}  // namespace HAMMER
