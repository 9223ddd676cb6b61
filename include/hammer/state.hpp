#pragma once

/** @file
 * State and Signals: the two polymorphic dictionaries of HAMMER.
 */

#include <boost/make_shared.hpp>
#include <boost/shared_ptr.hpp>

#include <hammer/detail/dictionary.hpp>

namespace HAMMER {

/**
 * The world state at one time step: named *aspects* (joint angles, object
 * positions...) of any copyable type.
 *
 * @code
 *   State::Ptr s = State::make();
 *   s->put<double>("x", 1.0);
 *   double x = s->get<double>("x");
 * @endcode
 *
 * A State handed to the Core or to a model is shared as a KPtr and must not
 * change afterwards.
 *
 * Thread safety: const member functions may run concurrently from any number
 * of threads; put/erase/clear must not run concurrently with anything else on
 * the same State.
 */
class State : public detail::Dictionary {
 public:
  typedef boost::shared_ptr<State> Ptr;
  typedef boost::shared_ptr<const State> KPtr;

  State() : Dictionary("State") {}
  State(const State& other) = default;
  State& operator=(const State& other) = default;
  State(State&& other) noexcept = default;
  State& operator=(State&& other) noexcept = default;
  ~State() = default;

  /**
   * A new, empty State. It may reuse the storage of a State made earlier
   * on this thread that nobody holds any more (its values gone, its
   * capacity kept), so that a model making a State every step allocates
   * nothing in the steady state.
   */
  static Ptr make();
};

/**
 * Commands produced by an inverse model and consumed by a forward model.
 * Same interface and thread-safety rules as State, but a distinct type.
 */
class Signals : public detail::Dictionary {
 public:
  typedef boost::shared_ptr<Signals> Ptr;
  typedef boost::shared_ptr<const Signals> KPtr;

  Signals() : Dictionary("Signals") {}
  Signals(const Signals& other) = default;
  Signals& operator=(const Signals& other) = default;
  Signals(Signals&& other) noexcept = default;
  Signals& operator=(Signals&& other) noexcept = default;
  ~Signals() = default;

  /** A new, empty Signals; may reuse storage as State::make() does. */
  static Ptr make();
};

}  // namespace HAMMER
