#include <hammer/child_reset.hpp>

#include <boost/make_shared.hpp>

namespace HAMMER {

ChildReset::Ptr ChildReset::attach(Core& core, const StringVector& children) {
  // Core::confidence() names an unknown pair in its UsageError.
  for (const std::string& child : children) static_cast<void>(core.confidence(child));
  Ptr reset = boost::make_shared<ChildReset>(children);
  // The observer lives inside the Core, so the raw pointer to it never dangles.
  Core* owner = &core;
  core.addStepObserver([reset, owner](const StepInfo&) { reset->afterStep(*owner); });
  return reset;
}

void ChildReset::afterStep(Core& core) {
  if (!requested_.exchange(false, std::memory_order_acq_rel)) return;
  // Observers run after the step's pairs: the reset applies at once, before
  // the next step starts.
  for (const std::string& child : children_) core.resetConfidence(child);
  resets_.fetch_add(1, std::memory_order_acq_rel);
}

}  // namespace HAMMER
