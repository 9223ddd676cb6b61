#include <hammer/macarena/icub/icub_models.hpp>

#include <boost/make_shared.hpp>

#include <hammer/errors.hpp>
#include <hammer/skeleton/angles.hpp>

#include <hammer/macarena/icub/icub_imitation.hpp>
#include "util/format.hpp"

namespace HAMMER {
namespace macarena {
namespace icub {

const char* exclusionGroup(Arm arm) { return arm == Arm::Left ? "icub.left_arm" : "icub.right_arm"; }

namespace {
PositionInstruction poseInstruction(Arm arm, Pose pose, double duration) {
  PositionInstruction instruction;
  instruction.arm = part(arm);
  instruction.targets = poseJoints(arm, pose);
  instruction.duration = duration;
  return instruction;
}
}  // namespace

IcubPoseInverseModel::IcubPoseInverseModel(Arm arm, Pose pose, double duration)
    : PoseInverseModel(arm, pose, makeSignals(poseInstruction(arm, pose, duration))),
      instruction_(poseInstruction(arm, pose, duration)) {}

IcubForwardModel::IcubForwardModel(const Interpreter::Ptr& interpreter, const IcubForwardOptions& options)
    : ForwardModel("icub_arms"),
      interpreter_(interpreter),
      options_(options),
      position_(HAMMER::icub::kPositionInstruction),
      velocity_(HAMMER::icub::kVelocityInstruction) {
  if (!interpreter_) throw UsageError("IcubForwardModel: null interpreter");
}

std::array<double, 3> IcubForwardModel::armAnglesAt(Arm arm, const JointVector& q) {
  // The other arm hangs at its resting joints; it does not enter this arm's angles.
  const Arm other = arm == Arm::Left ? Arm::Right : Arm::Left;
  return armAnglesBeside(arm, q, poseJoints(other, Pose::Resting), robotArmAngles);
}

State::KPtr IcubForwardModel::execute(const Signals::KPtr& signals) {
  const auto* position = signals->find<PositionInstruction>(position_);
  const auto* velocity = signals->find<VelocityInstruction>(velocity_);
  if ((position == nullptr) == (velocity == nullptr)) {
    throw UsageError(std::string("IcubForwardModel: Signals must hold exactly one of ") +
                     HAMMER::icub::kPositionInstruction + " and " + HAMMER::icub::kVelocityInstruction);
  }
  const Part moved = position != nullptr ? position->arm : velocity->arm;
  const Arm arm = armOf(moved);
  if (position != nullptr) {
    interpreter_->execute(*position);
  } else {
    interpreter_->execute(*velocity);
  }
  // The motion always runs to its end before the encoders are read: the
  // prediction is where the instruction takes the arm, whichever pair of the
  // arm ran before.
  const bool fixed = interpreter_->options().settle == HAMMER::icub::SettleMode::FixedWait;
  const bool settled =
      fixed ? interpreter_->settle(moved) : interpreter_->waitMotionDone(moved, options_.settleTimeout);
  if (!settled) {
    throw Error(std::string("iCub ") + armName(arm) + " arm did not settle within " +
                format::fixed(fixed ? interpreter_->options().fixedWait : options_.settleTimeout, 6) + " s");
  }
  const EncoderReading reading = interpreter_->encoders(moved);
  const std::array<double, 3> angles = armAnglesAt(arm, reading.positions);
  const StringVector& names = armAspects(arm);
  const State::Ptr prediction = State::make();
  for (std::size_t i = 0; i < 3; ++i) prediction->put(names[i], angles[i]);
  return prediction;
}

Interpreter::Ptr restingInterpreter(const HAMMER::icub::InterpreterOptions& options) {
  return Interpreter::simulated(poseJoints(Arm::Left, Pose::Resting), poseJoints(Arm::Right, Pose::Resting),
                                options);
}

IcubRobot::IcubRobot(const IcubRobotOptions& options) : IcubRobot(restingInterpreter(), options) {}

IcubRobot::IcubRobot(const Interpreter::Ptr& interpreter, const IcubRobotOptions& options)
    : interpreter_(interpreter),
      options_(options),
      forward_(boost::make_shared<IcubForwardModel>(interpreter, options.forward)) {}

void IcubRobot::registerPosePairs(Core& core) {
  for (Arm arm : kArms) {
    PairOptions pairOptions;
    pairOptions.exclusionGroup = exclusionGroup(arm);
    pairOptions.resources = {exclusionGroup(arm)};
    for (Pose pose : kPoses) {
      core.registerPair(boost::make_shared<IcubPoseInverseModel>(arm, pose, options_.moveDuration), forward_,
                        pairOptions);
    }
  }
}

std::unique_ptr<ImitationBody> IcubRobot::imitationBody(std::ostream& out) {
  return std::unique_ptr<ImitationBody>(new IcubImitationBody(restingInterpreter(options_.bodySettle), &out));
}

boost::shared_ptr<ClosedLoopBody> IcubRobot::closedLoopBody() {
  return boost::make_shared<IcubClosedLoopBody>(options_.dynamics);
}

}  // namespace icub
}  // namespace macarena
}  // namespace HAMMER
