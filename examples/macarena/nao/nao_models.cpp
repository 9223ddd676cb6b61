#include "macarena/nao/nao_models.hpp"

#include <boost/make_shared.hpp>

#include <hammer/skeleton/angles.hpp>

#include "macarena/nao/nao_trajectory.hpp"

namespace HAMMER {
namespace macarena {
namespace nao {

namespace {

std::array<AspectKey, 4> jointKeys(Arm arm) {
  const auto& n = jointNames(arm);
  return {{AspectKey(n[0]), AspectKey(n[1]), AspectKey(n[2]), AspectKey(n[3])}};
}

std::array<AspectKey, 3> angleKeys(Arm arm) {
  const StringVector& n = armAspects(arm);
  return {{AspectKey(n[0]), AspectKey(n[1]), AspectKey(n[2])}};
}

}  // namespace

NaoPoseInverseModel::NaoPoseInverseModel(Arm arm, Pose pose)
    : InverseModel(pairName(arm, pose), armAspects(arm)),
      arm_(arm),
      pose_(pose),
      joints_(poseJoints(arm, pose)) {
  const std::array<AspectKey, 4> keys = jointKeys(arm);
  const Signals::Ptr s = Signals::make();
  s->put(keys[0], joints_.shoulderPitch);
  s->put(keys[1], joints_.shoulderRoll);
  s->put(keys[2], joints_.elbowYaw);
  s->put(keys[3], joints_.elbowRoll);
  signals_ = s;
}

Signals::KPtr NaoPoseInverseModel::execute(const State::KPtr& /*current*/, const State::KPtr& /*target*/,
                                           const ConfidenceMap& /*dependencies*/) {
  return signals_;
}

NaoArmForwardModel::NaoArmForwardModel(Arm arm)
    : ForwardModel(std::string("nao_") + armName(arm) + "_arm"),
      arm_(arm),
      joints_(jointKeys(arm)),
      angles_(angleKeys(arm)) {}

State::KPtr NaoArmForwardModel::execute(const Signals::KPtr& signals) {
  ArmJoints commanded;
  commanded.shoulderPitch = signals->get<double>(joints_[0]);
  commanded.shoulderRoll = signals->get<double>(joints_[1]);
  commanded.elbowYaw = signals->get<double>(joints_[2]);
  commanded.elbowRoll = signals->get<double>(joints_[3]);
  const Arm other = arm_ == Arm::Left ? Arm::Right : Arm::Left;
  const ArmJoints resting = poseJoints(other, Pose::Resting);
  const skeleton::ArmAngles all =
      arm_ == Arm::Left ? robotArmAngles(commanded, resting) : robotArmAngles(resting, commanded);
  const std::array<double, 3> mine = armAngles(all, arm_);
  const State::Ptr prediction = recycledState(buffer_);
  for (std::size_t i = 0; i < 3; ++i) prediction->put(angles_[i], mine[i]);
  return prediction;
}

void NaoRobot::registerPosePairs(Core& core) {
  for (Arm arm : kArms) {
    for (Pose pose : kPoses) {
      core.registerPair(boost::make_shared<NaoPoseInverseModel>(arm, pose),
                        boost::make_shared<NaoArmForwardModel>(arm));
    }
  }
}

std::unique_ptr<ImitationBody> NaoRobot::imitationBody(std::ostream& out) {
  return std::unique_ptr<ImitationBody>(new NaoTrajectoryBody(out));
}

}  // namespace nao
}  // namespace macarena
}  // namespace HAMMER
