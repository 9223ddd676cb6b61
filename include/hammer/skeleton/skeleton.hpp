#pragma once

/** @file
 * Skeleton frames: joints, 3-D vectors and one tracked body per time step.
 *
 * Coordinates are metres in the sensor's camera frame (Kinect v1 "skeleton
 * space": origin at the sensor, y up, z pointing from the sensor towards the
 * person). Left and right are always the *person's own* left and right:
 * every reader maps its format so that Joint::LeftShoulder is the person's
 * left shoulder (see docs/recording_format.md).
 */

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include <hammer/errors.hpp>

namespace HAMMER {
namespace skeleton {

/** A point or a direction in metres. */
struct Vector3 {
  double x = 0;
  double y = 0;
  double z = 0;

  constexpr Vector3() = default;
  constexpr Vector3(double xv, double yv, double zv) : x(xv), y(yv), z(zv) {}

  constexpr Vector3 operator+(const Vector3& o) const { return {x + o.x, y + o.y, z + o.z}; }
  constexpr Vector3 operator-(const Vector3& o) const { return {x - o.x, y - o.y, z - o.z}; }
  constexpr Vector3 operator-() const { return {-x, -y, -z}; }
  constexpr Vector3 operator*(double s) const { return {x * s, y * s, z * s}; }
  constexpr Vector3 operator/(double s) const { return {x / s, y / s, z / s}; }
  Vector3& operator+=(const Vector3& o) {
    x += o.x;
    y += o.y;
    z += o.z;
    return *this;
  }
  Vector3& operator-=(const Vector3& o) {
    x -= o.x;
    y -= o.y;
    z -= o.z;
    return *this;
  }
  Vector3& operator*=(double s) {
    x *= s;
    y *= s;
    z *= s;
    return *this;
  }

  constexpr double dot(const Vector3& o) const { return x * o.x + y * o.y + z * o.z; }
  constexpr Vector3 cross(const Vector3& o) const {
    return {y * o.z - z * o.y, z * o.x - x * o.z, x * o.y - y * o.x};
  }
  double norm() const { return std::sqrt(dot(*this)); }
  /** This vector scaled to length 1; the zero vector stays the zero vector. */
  Vector3 normalized() const {
    const double n = norm();
    return n > 0 ? *this / n : Vector3();
  }

  friend constexpr Vector3 operator*(double s, const Vector3& v) { return v * s; }
  friend constexpr bool operator==(const Vector3& a, const Vector3& b) {
    return a.x == b.x && a.y == b.y && a.z == b.z;
  }
  friend constexpr bool operator!=(const Vector3& a, const Vector3& b) { return !(a == b); }
};

/**
 * Angle between two directions in radians, in [0, π].
 * Computed as atan2(|a×b|, a·b), accurate near 0 and π. Returns 0 if either
 * vector is zero.
 */
double angleBetween(const Vector3& a, const Vector3& b);

/**
 * The body joints: the union of the OpenNI/NITE 15-joint skeleton and the
 * Kinect SDK v1 20-joint skeleton, named by body part.
 *
 * NITE has no wrists, ankles or hip centre; its "neck" is ShoulderCenter and
 * its "torso" is Spine.
 */
enum class Joint {
  Head,
  ShoulderCenter,
  Spine,
  HipCenter,
  LeftShoulder,
  LeftElbow,
  LeftWrist,
  LeftHand,
  RightShoulder,
  RightElbow,
  RightWrist,
  RightHand,
  LeftHip,
  LeftKnee,
  LeftAnkle,
  LeftFoot,
  RightHip,
  RightKnee,
  RightAnkle,
  RightFoot
};

/** Number of values of Joint. */
constexpr std::size_t kJointCount = 20;

/** The index of @p joint in Skeleton::joints. */
constexpr std::size_t jointIndex(Joint joint) { return static_cast<std::size_t>(joint); }

/**
 * snake_case name of @p joint: "head", "shoulder_center", "spine",
 * "hip_center", "left_shoulder", "left_elbow", ..., "right_foot".
 * Returns "unknown" for a value outside the enumeration.
 */
const char* jointName(Joint joint);

/**
 * The joint named @p name (as jointName() spells it, or one of the NITE
 * aliases "neck" → ShoulderCenter and "torso" → Spine). Case-sensitive.
 * @return false (and leaves @p joint unchanged) if the name is unknown
 */
bool jointFromName(const std::string& name, Joint& joint);

/** Same as jointFromName(const std::string&, Joint&), without building a string. */
bool jointFromName(const char* name, std::size_t length, Joint& joint);

/** Every joint, in enumeration order (the Kinect SDK v1 layout, 20 joints). */
const std::vector<Joint>& allJoints();

/**
 * The 15 joints of the OpenNI/NITE skeleton: head, shoulder_center (neck),
 * spine (torso), shoulders, elbows, hands, hips, knees, feet.
 */
const std::vector<Joint>& niteJoints();

/** One joint of one frame. An untracked joint has no meaningful position. */
struct JointSample {
  Vector3 position;
  bool tracked = false;
};

/** The tracked body at one time step. */
struct Skeleton {
  /** Seconds; the time base depends on the source (see docs/recording_format.md). */
  double time = 0;
  /** Indexed by jointIndex(Joint). */
  std::array<JointSample, kJointCount> joints{};
  /** Per-frame label when the format has one (PRECOG action number), else -1. */
  int label = -1;
  /**
   * Tracking id of the body (the CSV `body` column, a tracker's person id);
   * 0 when the format has none.
   */
  std::int64_t body = 0;

  const JointSample& operator[](Joint joint) const { return joints[jointIndex(joint)]; }
  JointSample& operator[](Joint joint) { return joints[jointIndex(joint)]; }

  /** True if @p joint is tracked in this frame. */
  bool has(Joint joint) const { return joints[jointIndex(joint)].tracked; }

  /** Marks @p joint tracked at @p position. */
  void set(Joint joint, const Vector3& position) {
    JointSample& s = joints[jointIndex(joint)];
    s.position = position;
    s.tracked = true;
  }

  /** Position of @p joint. @throws MissingJointError if it is not tracked */
  const Vector3& position(Joint joint) const;

  /** Number of tracked joints. */
  std::size_t trackedCount() const;

  /** Resets to the default: time 0, label -1, body 0, every joint untracked. */
  void clear() { *this = Skeleton(); }
};

/** A computation needed a joint that the frame does not track. */
class MissingJointError : public Error {
 public:
  MissingJointError(Joint joint, const std::string& message);
  Joint joint() const { return joint_; }

 private:
  Joint joint_;
};

}  // namespace skeleton
}  // namespace HAMMER
