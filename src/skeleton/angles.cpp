#include <hammer/skeleton/angles.hpp>

#include <string>

namespace HAMMER {
namespace skeleton {

namespace {

// Below this length (metres) two joints are taken to coincide and no angle exists.
constexpr double kMinSegment = 1e-9;

struct Side {
  Joint shoulder, elbow, wrist, hand, hip, otherShoulder;
};

constexpr Side kLeft = {Joint::LeftShoulder, Joint::LeftElbow, Joint::LeftWrist,
                        Joint::LeftHand,     Joint::LeftHip,   Joint::RightShoulder};
constexpr Side kRight = {Joint::RightShoulder, Joint::RightElbow, Joint::RightWrist,
                         Joint::RightHand,     Joint::RightHip,   Joint::LeftShoulder};

Vector3 segment(const Skeleton& f, Joint from, Joint to) {
  const Vector3 v = f[to].position - f[from].position;
  if (v.norm() < kMinSegment) {
    throw MissingJointError(to, std::string("cannot compute an arm angle: ") + jointName(from) + " and " +
                                    jointName(to) + " are at the same position");
  }
  return v;
}

void require(const Skeleton& f, Joint j, const char* what) {
  if (!f.has(j)) {
    throw MissingJointError(
        j, std::string("cannot compute ") + what + ": joint " + jointName(j) + " is not tracked");
  }
}

void armAngles(const Skeleton& f, const Side& side, double& armShoulder, double& armHip, double& elbow) {
  require(f, side.shoulder, "the arm angles");
  require(f, side.elbow, "the arm angles");
  const Vector3 upperArm = segment(f, side.shoulder, side.elbow);

  // The shoulder line pointing outward, from the body's centre line.
  Vector3 outward;
  if (f.has(Joint::ShoulderCenter)) {
    outward = segment(f, Joint::ShoulderCenter, side.shoulder);
  } else if (f.has(side.otherShoulder)) {
    outward = segment(f, side.otherShoulder, side.shoulder);
  } else {
    throw MissingJointError(Joint::ShoulderCenter,
                            std::string("cannot compute the arm-shoulder angle: neither "
                                        "shoulder_center nor ") +
                                jointName(side.otherShoulder) + " is tracked");
  }
  armShoulder = angleBetween(upperArm, outward);

  // The trunk pointing down.
  Vector3 down;
  if (f.has(side.hip)) {
    down = segment(f, side.shoulder, side.hip);
  } else if (f.has(Joint::ShoulderCenter) && f.has(Joint::HipCenter)) {
    down = segment(f, Joint::ShoulderCenter, Joint::HipCenter);
  } else if (f.has(Joint::ShoulderCenter) && f.has(Joint::Spine)) {
    down = segment(f, Joint::ShoulderCenter, Joint::Spine);
  } else if (f.has(Joint::ShoulderCenter) && f.has(Joint::Head)) {
    // The neck continues the trunk: head -> shoulder_center points down it.
    down = segment(f, Joint::Head, Joint::ShoulderCenter);
  } else {
    throw MissingJointError(side.hip, std::string("cannot compute the arm-hip angle: ") +
                                          jointName(side.hip) +
                                          " is not tracked and there is no shoulder_center with "
                                          "hip_center, spine or head");
  }
  armHip = angleBetween(upperArm, down);

  Joint end = side.hand;
  if (!f.has(end)) end = side.wrist;
  if (!f.has(end)) {
    throw MissingJointError(side.hand, std::string("cannot compute the elbow angle: neither ") +
                                           jointName(side.hand) + " nor " + jointName(side.wrist) +
                                           " is tracked");
  }
  elbow = angleBetween(segment(f, side.elbow, side.shoulder), segment(f, side.elbow, end));
}

}  // namespace

ArmAngles computeArmAngles(const Skeleton& frame) {
  ArmAngles a;
  armAngles(frame, kLeft, a.leftArmShoulder, a.leftArmHip, a.leftElbow);
  armAngles(frame, kRight, a.rightArmShoulder, a.rightArmHip, a.rightElbow);
  return a;
}

const AspectKey& leftArmShoulderKey() {
  static const AspectKey key(kLeftArmShoulder);
  return key;
}
const AspectKey& leftArmHipKey() {
  static const AspectKey key(kLeftArmHip);
  return key;
}
const AspectKey& leftElbowKey() {
  static const AspectKey key(kLeftElbow);
  return key;
}
const AspectKey& rightArmShoulderKey() {
  static const AspectKey key(kRightArmShoulder);
  return key;
}
const AspectKey& rightArmHipKey() {
  static const AspectKey key(kRightArmHip);
  return key;
}
const AspectKey& rightElbowKey() {
  static const AspectKey key(kRightElbow);
  return key;
}

const StringVector& armAngleAspects() {
  static const StringVector names = {kLeftArmShoulder,  kLeftArmHip,  kLeftElbow,
                                     kRightArmShoulder, kRightArmHip, kRightElbow};
  return names;
}

void putArmAngles(State& state, const ArmAngles& angles) {
  state.put<double>(leftArmShoulderKey(), angles.leftArmShoulder);
  state.put<double>(leftArmHipKey(), angles.leftArmHip);
  state.put<double>(leftElbowKey(), angles.leftElbow);
  state.put<double>(rightArmShoulderKey(), angles.rightArmShoulder);
  state.put<double>(rightArmHipKey(), angles.rightArmHip);
  state.put<double>(rightElbowKey(), angles.rightElbow);
}

ArmAngles getArmAngles(const State& state) {
  ArmAngles a;
  a.leftArmShoulder = state.get<double>(leftArmShoulderKey());
  a.leftArmHip = state.get<double>(leftArmHipKey());
  a.leftElbow = state.get<double>(leftElbowKey());
  a.rightArmShoulder = state.get<double>(rightArmShoulderKey());
  a.rightArmHip = state.get<double>(rightArmHipKey());
  a.rightElbow = state.get<double>(rightElbowKey());
  return a;
}

State::Ptr armAngleState(const Skeleton& frame) {
  const ArmAngles angles = computeArmAngles(frame);
  State::Ptr state = State::make();
  putArmAngles(*state, angles);
  return state;
}

}  // namespace skeleton
}  // namespace HAMMER
