#pragma once

/** @file
 * The decision rule, the Macarena finite-state machine and the high-level
 * dance inverse model (paper, end of IV-B and IV-C).
 *
 * Pair graph built by runMacarena():
 *
 *     left_resting  left_extended  left_crossed  left_to_head  left_to_hip
 *     right_resting right_extended right_crossed right_to_head right_to_hip
 *            \        \        |         /          /
 *             +--------+-------+--------+----------+
 *                              |
 *                        macarena_dance      (depends on all ten)
 */

#include <cstddef>
#include <cstdint>
#include <functional>
#include <mutex>
#include <string>
#include <vector>

#include <hammer/child_reset.hpp>
#include <hammer/confidence.hpp>
#include <hammer/core.hpp>
#include <hammer/forward_model.hpp>
#include <hammer/inverse_model.hpp>

#include "macarena/macarena.hpp"

namespace HAMMER {
namespace macarena {

/**
 * The pose of @p arm whose pair has the highest confidence in @p confidences
 * (ties go to the pose first in kPoses).
 * @throws UsageError if a pair of that arm is missing from @p confidences
 */
Pose bestPose(const ConfidenceMap& confidences, Arm arm);

/** The decision of one interval. */
struct IntervalDecision {
  std::size_t index = 0;                        ///< 0-based interval number
  std::size_t firstFrame = 0;                   ///< 0-based index of the interval's first frame
  std::size_t lastFrame = 0;                    ///< index of its last frame (inclusive)
  Figure figure{Pose::Resting, Pose::Resting};  ///< the pose chosen for each arm
};

/**
 * The paper's decision rule: every @p interval frames take the
 * highest-confidence pair of each arm as the user's pose; the confidences
 * are then reset, so that each interval is judged on its own frames (the
 * dance model asks its ChildReset for that).
 *
 * Thread safety: none; one decider per thread of use.
 */
class IntervalDecider {
 public:
  /** @throws UsageError if @p interval is 0 */
  explicit IntervalDecider(std::size_t interval = 15);

  /**
   * Counts one frame whose confidences (as after the frame's step) are
   * @p confidences. On the last frame of an interval, fills @p decision and
   * returns true.
   * @throws UsageError as bestPose()
   */
  bool add(const ConfidenceMap& confidences, IntervalDecision& decision);

  std::size_t interval() const { return interval_; }
  /** Frames counted so far. */
  std::size_t frames() const { return frames_; }

 private:
  std::size_t interval_;
  std::size_t frames_ = 0;
};

/** Settings of MacarenaFsm. */
struct FsmOptions {
  /**
   * Consecutive decisions that are neither the current figure nor the next
   * one that the FSM tolerates (a misrecognised interval, a transition)
   * before it gives the performance up. 0 makes every deviation fatal.
   */
  std::size_t tolerance = 1;
};

/**
 * The finite-state machine over (left pose, right pose) whose only valid
 * transitions are those of the Macarena (see choreography()):
 *
 *     idle --(rest,rest)--> S0 --(rest,ext)--> S1 --(ext,ext)--> S2 --> ... --> S8 = complete
 *      ^  \____(rest,ext)______________________^
 *      |   each Sk loops on its own figure; the figure of S(k+1) advances;
 *      +-- anything else, for more than `tolerance` decisions in a row
 *
 * A performance may start from (resting, resting) or directly with its first
 * move (resting, extended); a performance given up judges the figure that
 * ended it as from idle. Reaching S8 reports one complete performance;
 * the FSM then waits for the next one (staying on (to_hip, to_hip) reports
 * nothing more).
 *
 * Thread safety: none (the dance model serialises its use).
 */
class MacarenaFsm {
 public:
  explicit MacarenaFsm(const FsmOptions& options = FsmOptions());

  /** Feeds one decision. Returns true if it completes a performance. */
  bool feed(const Figure& figure);

  /** Index in choreography() of the last figure matched, or -1 when idle. */
  int state() const { return state_; }
  /** Complete performances since construction or reset(). */
  std::size_t completed() const { return completed_; }
  /** Back to idle, count cleared. */
  void reset();

 private:
  FsmOptions options_;
  int state_ = -1;
  std::size_t deviations_ = 0;
  std::size_t completed_ = 0;
};

/** One complete performance of the Macarena. */
struct DanceDetection {
  std::size_t number = 0;         ///< 1 for the first performance detected, 2 ...
  std::size_t firstInterval = 0;  ///< interval whose decision started the performance
  std::size_t lastInterval = 0;   ///< interval whose decision completed it
  std::size_t firstFrame = 0;     ///< first frame of firstInterval (0-based step count)
  std::size_t lastFrame = 0;      ///< last frame of lastInterval
};

/** Settings of the dance model. */
struct DanceOptions {
  std::size_t interval = 15;  ///< frames per decision, as IntervalDecider
  FsmOptions fsm;
};

/**
 * The high-level inverse model of the dance: it depends on the ten pose
 * pairs (allPairNames()), applies the interval rule to their confidences and
 * runs MacarenaFsm on the decisions. After each decision it resets its
 * children's confidences itself, through the ChildReset that registerWith()
 * attaches (the reset follows at the end of the step), so the application
 * only reads: decisions(), detections().
 *
 * It subscribes to no aspect and returns empty Signals; DanceModel::make
 * gives it a trivial forward model (an empty prediction, so the Macarena
 * confidence function adds 0 to the dance pair).
 *
 * Thread safety: the Core never runs the pair concurrently with itself;
 * detections(), decisions() and detectionCount() may be called from any
 * thread at any time (they lock). The handler runs on a Core thread.
 */
class DanceModel : public InverseModel {
 public:
  typedef boost::shared_ptr<DanceModel> Ptr;
  typedef std::function<void(const DanceDetection&)> Handler;

  /** Name of the dance pair. */
  static const char* pairName() { return "macarena_dance"; }

  /** @throws UsageError if options.interval is 0 */
  explicit DanceModel(const DanceOptions& options = DanceOptions());

  /**
   * Registers a new dance model and its trivial forward model with @p core,
   * after the ten pose pairs, and attaches the ChildReset that resets them
   * after every decision.
   */
  static Ptr registerWith(Core& core, const DanceOptions& options = DanceOptions());

  /** Called (on a Core thread) for every detection. Set it before the first step. */
  void setHandler(const Handler& handler);

  /** Every detection so far. */
  std::vector<DanceDetection> detections() const;
  std::size_t detectionCount() const;
  /** Every interval decision the model took, in order. */
  std::vector<IntervalDecision> decisions() const;
  /** The decisions from the @p first-th on (0-based), in order. */
  std::vector<IntervalDecision> decisionsSince(std::size_t first) const;
  std::size_t decisionCount() const;
  /** Resets of the pose pairs' confidences so far (one per decision). */
  std::uint64_t resets() const;

 protected:
  Signals::KPtr execute(const State::KPtr& current, const State::KPtr& target,
                        const ConfidenceMap& dependencies) override;

 private:
  DanceOptions options_;
  IntervalDecider decider_;
  MacarenaFsm fsm_;
  std::size_t startInterval_ = 0;
  std::size_t startFrame_ = 0;
  Signals::KPtr empty_;
  ChildReset::Ptr reset_;  // set by registerWith() before the first step
  Handler handler_;
  mutable std::mutex mutex_;  // guards detections_ and decisions_
  std::vector<DanceDetection> detections_;
  std::vector<IntervalDecision> decisions_;
};

}  // namespace macarena
}  // namespace HAMMER
