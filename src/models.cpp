#include <hammer/forward_model.hpp>
#include <hammer/inverse_model.hpp>

#include <set>

namespace HAMMER {

namespace {

void checkNames(const std::string& model, const StringVector& names, const char* what) {
  std::set<std::string> seen;
  for (const std::string& name : names) {
    if (name.empty()) throw RegistrationError(model, std::string("an empty name in its ") + what);
    if (!seen.insert(name).second)
      throw RegistrationError(model, "'" + name + "' appears twice in its " + what);
  }
}

}  // namespace

InverseModel::InverseModel(const std::string& name, const StringVector& subscriptions,
                           const StringVector& dependencies)
    : name_(name), subscriptions_(subscriptions), dependencies_(dependencies) {
  if (name_.empty()) throw RegistrationError(name_, "an inverse model needs a name");
  checkNames(name_, subscriptions_, "subscriptions");
  checkNames(name_, dependencies_, "dependencies");
  for (const std::string& dependency : dependencies_)
    if (dependency == name_) throw RegistrationError(name_, "a model cannot depend on itself");
}

InverseModel::~InverseModel() = default;

Signals::KPtr InverseModel::compute(const State::KPtr& current, const State::KPtr& target,
                                    const ConfidenceMap& dependencies) {
  Signals::KPtr signals = execute(current, target, dependencies);
  if (!signals) throw UsageError("inverse model '" + name_ + "' returned null Signals");
  return signals;
}

SimpleInverseModel::SimpleInverseModel(const std::string& name, const StringVector& subscriptions,
                                       const StringVector& dependencies, const DependentFunction& function)
    : InverseModel(name, subscriptions, dependencies), function_(function) {
  if (!function_) throw RegistrationError(name, "the inverse function is empty");
}

SimpleInverseModel::Ptr SimpleInverseModel::make(const std::string& name, const StringVector& subscriptions,
                                                 const Function& function) {
  if (!function) throw RegistrationError(name, "the inverse function is empty");
  DependentFunction adapter = [function](const State::KPtr& current, const State::KPtr& target,
                                         const ConfidenceMap&) { return function(current, target); };
  return boost::make_shared<SimpleInverseModel>(name, subscriptions, StringVector(), adapter);
}

SimpleInverseModel::Ptr SimpleInverseModel::make(const std::string& name, const StringVector& subscriptions,
                                                 const StringVector& dependencies,
                                                 const DependentFunction& function) {
  return boost::make_shared<SimpleInverseModel>(name, subscriptions, dependencies, function);
}

Signals::KPtr SimpleInverseModel::execute(const State::KPtr& current, const State::KPtr& target,
                                          const ConfidenceMap& dependencies) {
  return function_(current, target, dependencies);
}

ForwardModel::ForwardModel(const std::string& name) : name_(name) {
  if (name_.empty()) throw RegistrationError(name_, "a forward model needs a name");
}

ForwardModel::~ForwardModel() = default;

State::KPtr ForwardModel::compute(const Signals::KPtr& signals) {
  State::KPtr prediction = execute(signals);
  if (!prediction) throw UsageError("forward model '" + name_ + "' returned a null State");
  return prediction;
}

State::Ptr ForwardModel::recycledState(State::Ptr& buffer) {
  if (!buffer || buffer.use_count() != 1) buffer = State::make();
  return buffer;
}

SimpleForwardModel::SimpleForwardModel(const std::string& name, const Function& function)
    : ForwardModel(name), function_(function) {
  if (!function_) throw RegistrationError(name, "the forward function is empty");
}

SimpleForwardModel::Ptr SimpleForwardModel::make(const std::string& name, const Function& function) {
  return boost::make_shared<SimpleForwardModel>(name, function);
}

State::KPtr SimpleForwardModel::execute(const Signals::KPtr& signals) { return function_(signals); }

}  // namespace HAMMER
