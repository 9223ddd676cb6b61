#include <hammer/skeleton/skeleton.hpp>

#include <cstring>

namespace HAMMER {
namespace skeleton {

namespace {

// Indexed by jointIndex(); must follow the order of enum class Joint.
const char* const kJointNames[kJointCount] = {
    "head",        "shoulder_center", "spine",      "hip_center",     "left_shoulder",
    "left_elbow",  "left_wrist",      "left_hand",  "right_shoulder", "right_elbow",
    "right_wrist", "right_hand",      "left_hip",   "left_knee",      "left_ankle",
    "left_foot",   "right_hip",       "right_knee", "right_ankle",    "right_foot"};

bool equals(const char* name, std::size_t length, const char* literal) {
  return std::strlen(literal) == length && std::memcmp(name, literal, length) == 0;
}

}  // namespace

double angleBetween(const Vector3& a, const Vector3& b) {
  const double sine = a.cross(b).norm();
  const double cosine = a.dot(b);
  if (sine == 0 && cosine == 0) return 0;
  return std::atan2(sine, cosine);
}

const char* jointName(Joint joint) {
  const std::size_t i = jointIndex(joint);
  return i < kJointCount ? kJointNames[i] : "unknown";
}

bool jointFromName(const char* name, std::size_t length, Joint& joint) {
  for (std::size_t i = 0; i < kJointCount; ++i) {
    if (equals(name, length, kJointNames[i])) {
      joint = static_cast<Joint>(i);
      return true;
    }
  }
  // NITE names for the two joints whose body-part names differ.
  if (equals(name, length, "neck")) {
    joint = Joint::ShoulderCenter;
    return true;
  }
  if (equals(name, length, "torso")) {
    joint = Joint::Spine;
    return true;
  }
  return false;
}

bool jointFromName(const std::string& name, Joint& joint) {
  return jointFromName(name.data(), name.size(), joint);
}

const std::vector<Joint>& allJoints() {
  static const std::vector<Joint> joints = [] {
    std::vector<Joint> v;
    for (std::size_t i = 0; i < kJointCount; ++i) v.push_back(static_cast<Joint>(i));
    return v;
  }();
  return joints;
}

const std::vector<Joint>& niteJoints() {
  static const std::vector<Joint> joints = {
      Joint::Head,     Joint::ShoulderCenter, Joint::Spine,      Joint::LeftShoulder, Joint::LeftElbow,
      Joint::LeftHand, Joint::RightShoulder,  Joint::RightElbow, Joint::RightHand,    Joint::LeftHip,
      Joint::LeftKnee, Joint::LeftFoot,       Joint::RightHip,   Joint::RightKnee,    Joint::RightFoot};
  return joints;
}

const Vector3& Skeleton::position(Joint joint) const {
  const JointSample& s = joints[jointIndex(joint)];
  if (!s.tracked) {
    throw MissingJointError(joint, std::string("joint ") + jointName(joint) + " is not tracked");
  }
  return s.position;
}

std::size_t Skeleton::trackedCount() const {
  std::size_t n = 0;
  for (const JointSample& s : joints) n += s.tracked ? 1 : 0;
  return n;
}

MissingJointError::MissingJointError(Joint joint, const std::string& message)
    : Error(message), joint_(joint) {}

}  // namespace skeleton
}  // namespace HAMMER
