#pragma once

/** @file
 * Inverse models: (current State, target State) -> Signals.
 */

#include <boost/function.hpp>
#include <boost/shared_ptr.hpp>
#include <string>

#include <hammer/confidence.hpp>
#include <hammer/state.hpp>

namespace HAMMER {

/**
 * Base class of inverse models. Subclass it for a model with memory; use
 * SimpleInverseModel::make for a memoryless function.
 *
 * A subclass passes its name, subscriptions and dependencies to the
 * constructor and implements execute(). The Core calls compute(), which
 * checks the result.
 *
 * @code
 *   class Reach : public InverseModel {
 *    public:
 *     Reach() : InverseModel("reach", StringVector{"hand"}) {}
 *    protected:
 *     Signals::KPtr execute(const State::KPtr& current, const State::KPtr& target,
 *                           const ConfidenceMap&) override { ... }
 *   };
 * @endcode
 *
 * Thread safety: the Core never runs one pair concurrently with itself, but
 * a model object registered in several pairs is called concurrently from
 * those pairs and must protect its own members.
 */
class InverseModel {
 public:
  typedef boost::shared_ptr<InverseModel> Ptr;
  typedef boost::shared_ptr<const InverseModel> KPtr;

  virtual ~InverseModel();
  InverseModel(const InverseModel&) = delete;
  InverseModel& operator=(const InverseModel&) = delete;

  /** The model's (and its pair's) name. */
  const std::string& name() const { return name_; }
  /** Names of the aspects the model reads. */
  const StringVector& subscriptions() const { return subscriptions_; }
  /** Names of the pairs whose confidences the model reads. */
  const StringVector& dependencies() const { return dependencies_; }

  /**
   * Runs the model once.
   * @param current the current State, restricted to the subscriptions
   * @param target the target State (may be null), restricted likewise
   * @param dependencies confidence of every pair named in dependencies()
   * @throws UsageError if execute() returns null; whatever execute() throws
   */
  Signals::KPtr compute(const State::KPtr& current, const State::KPtr& target,
                        const ConfidenceMap& dependencies);

 protected:
  /**
   * @throws RegistrationError if @p name is empty or a list holds an empty
   * name or a name twice
   */
  InverseModel(const std::string& name, const StringVector& subscriptions,
               const StringVector& dependencies = StringVector());

  /** The model itself. Must not return null. */
  virtual Signals::KPtr execute(const State::KPtr& current, const State::KPtr& target,
                                const ConfidenceMap& dependencies) = 0;

 private:
  std::string name_;
  StringVector subscriptions_;
  StringVector dependencies_;
};

/** An inverse model made from a function (paper, section III-B). */
class SimpleInverseModel : public InverseModel {
 public:
  typedef boost::shared_ptr<SimpleInverseModel> Ptr;
  typedef boost::shared_ptr<const SimpleInverseModel> KPtr;

  /** f(current, target) */
  typedef boost::function<Signals::KPtr(const State::KPtr&, const State::KPtr&)> Function;
  /** f(current, target, confidences of the dependencies) */
  typedef boost::function<Signals::KPtr(const State::KPtr&, const State::KPtr&, const ConfidenceMap&)>
      DependentFunction;

  /** A model without dependencies. Accepts functions, lambdas, boost/std::function. */
  static Ptr make(const std::string& name, const StringVector& subscriptions, const Function& function);
  /** A model that depends on the pairs named in @p dependencies. */
  static Ptr make(const std::string& name, const StringVector& subscriptions,
                  const StringVector& dependencies, const DependentFunction& function);

  SimpleInverseModel(const std::string& name, const StringVector& subscriptions,
                     const StringVector& dependencies, const DependentFunction& function);

 protected:
  Signals::KPtr execute(const State::KPtr& current, const State::KPtr& target,
                        const ConfidenceMap& dependencies) override;

 private:
  DependentFunction function_;
};

}  // namespace HAMMER
