#pragma once

/** @file
 * What hammer-ros2 adds around the live Macarena recogniser:
 *
 * - ConfidenceBank wraps a body's live::MacarenaBank and, after each of the
 *   body's frames, publishes every pair's confidence on /hammer/confidences
 *   (the confidence accumulated over the decision interval so far: the
 *   interval rule resets it after each decision);
 * - ImitationSink turns each decision into the Nao's joint trajectory: the
 *   joints of the pose decided for each arm (macarena::nao::poseJoints), in
 *   NAOqi's names, one point reached after one decision interval.
 *
 * Thread safety: both run on the router's thread (BodyBank, EventSink).
 */

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <hammer/live/events.hpp>
#include <hammer/live/router.hpp>

#include "macarena_bank.hpp"
#include "markers.hpp"
#include "messages.hpp"

namespace HAMMER {
namespace ros2 {

/** A body's Macarena bank that also publishes its pairs' confidences. */
class ConfidenceBank : public live::BodyBank {
 public:
  /** @p writer and @p ids must outlive the bank. */
  ConfidenceBank(std::int64_t body, std::unique_ptr<live::MacarenaBank> bank, ConfidencesWriter& writer,
                 BodyIds& ids);
  void frame(const live::Frame& frame, live::EventSink& sink) override;
  void retire(live::EventSink& sink) override;

 private:
  std::unique_ptr<live::MacarenaBank> bank_;
  ConfidencesWriter& writer_;
  std::string body_;
  std::vector<std::string> names_;
  std::vector<double> values_;
};

/**
 * Banks for BodyRouter: the Macarena bank of @p robot, wrapped in a
 * ConfidenceBank when @p confidences is not null.
 */
live::BankFactory rosBanks(macarena::RobotPairs& robot, const macarena::RecogniserOptions& options,
                           ConfidencesWriter* confidences, BodyIds& ids);

/** Publishes the Nao's imitation of every decision (see the file comment). */
class ImitationSink : public live::EventSink {
 public:
  /** @p writer must outlive the sink; @p duration: seconds to reach the pose. */
  ImitationSink(TrajectoryWriter& writer, double duration);
  void event(const live::Event& event) override;

  /** The eight NAOqi joint names, left arm first. */
  static const std::vector<std::string>& jointNames();

 private:
  TrajectoryWriter& writer_;
  double duration_;
  std::vector<TrajectoryPoint> point_;
};

}  // namespace ros2
}  // namespace HAMMER
