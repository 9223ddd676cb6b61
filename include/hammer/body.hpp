#pragma once

/** @file
 * Execution: the E of HAMMER. The same pairs that recognise a behaviour
 * drive the robot: the Signals a chosen pair's inverse model produced are
 * sent to a Body (paper, section III; the Nao imitating the user, the iCub
 * executing its instructions). See docs/execution.md.
 *
 *     Core step ──> StepInfo::outputs / Core::output(pair) ──> Body::execute(pair, signals)
 *                                                                 └─> send(): the robot's API
 */

#include <boost/shared_ptr.hpp>
#include <string>

#include <hammer/state.hpp>

namespace HAMMER {

class Core;

/**
 * A robot, a simulator or a trajectory writer that carries out Signals.
 * Subclasses implement send(); execute() checks its input and wraps what
 * send() throws so that the error names the pair.
 *
 * Thread safety: one thread at a time per Body, unless the subclass says
 * otherwise.
 */
class Body {
 public:
  typedef boost::shared_ptr<Body> Ptr;

  virtual ~Body();

  /**
   * Sends the Signals that pair @p pair produced to the body.
   * @throws UsageError if @p signals is null
   * @throws ExecutionError (naming the pair, keeping the original) if send() throws
   */
  void execute(const std::string& pair, const Signals::KPtr& signals);

 protected:
  /** Carries out @p signals, which pair @p pair produced. */
  virtual void send(const std::string& pair, const Signals& signals) = 0;
};

/**
 * Executes on @p body the Signals that @p pair produced in the last
 * completed step of @p core (Core::output(); CoreOptions::publishOutputs).
 * @throws UsageError if the pair is unknown, outputs are not published, or
 *   the pair produced no Signals in that step (skipped, failed, not run)
 * @throws ExecutionError as Body::execute()
 */
void execute(const Core& core, const std::string& pair, Body& body);

}  // namespace HAMMER
