// Attention from Python: the policies (TopKAttention, BudgetAttention, or a
// Python subclass of AttentionPolicy), the saliency functions, and the
// resource claims of PairOptions.

#include <pybind11/stl.h>

#include <boost/make_shared.hpp>

#include <hammer/attention.hpp>

#include "bindings.hpp"
#include "util/format.hpp"

namespace HAMMER {
namespace python {

namespace {

// A policy written in Python: the Core calls it on the stepping thread,
// without the GIL.
class PyAttentionPolicy : public AttentionPolicy {
 public:
  double saliency(const AttentionRequest& request) const override {
    GilAcquire gil;
    const py::function f = py::get_override(static_cast<const AttentionPolicy*>(this), "saliency");
    if (!f) return AttentionPolicy::saliency(request);
    try {
      return f(request).cast<double>();
    } catch (py::error_already_set& error) {
      throw PythonException(error);
    }
  }
  void grant(const std::string& resource, const AttentionRequest* requests, std::size_t count,
             bool* granted) const override {
    GilAcquire gil;
    const std::vector<AttentionRequest> list(requests, requests + count);
    const py::object chosen = callOverride(static_cast<const AttentionPolicy*>(this), "grant",
                                           "the attention policy", resource, list);
    // The policy returns the indices (into requests) it grants.
    for (const py::handle& i : chosen) {
      const long k = i.cast<long>();
      if (k < 0 || std::size_t(k) >= count)
        throw UsageError("the attention policy granted request " + std::to_string(k) + " of " +
                         std::to_string(count) + " for '" + resource + "'");
      granted[k] = true;
    }
  }
};

// The three saliencies as Python functions; a policy given one of them calls
// the C++ function, without the GIL.
SaliencyFunction saliencyFromPython(const py::object& f, const py::module_& m) {
  if (f.is_none() || f.is(m.attr("confidenceSaliency"))) return &confidenceSaliency;
  if (f.is(m.attr("meanConfidenceSaliency"))) return &meanConfidenceSaliency;
  if (f.is(m.attr("recentConfidenceSaliency"))) return &recentConfidenceSaliency;
  if (!PyCallable_Check(f.ptr())) throw UsageError("a saliency must be callable, not a " + pythonTypeName(f));
  PyRef function(f);
  return [function](const AttentionRequest& r) {
    GilAcquire gil;
    return callPython(function, r).cast<double>();
  };
}

}  // namespace

AttentionPolicy::Ptr attentionFromPython(py::handle policy) {
  if (policy.is_none()) return AttentionPolicy::Ptr();
  if (!py::isinstance<AttentionPolicy>(policy))
    throw UsageError("the attention policy is a " + pythonTypeName(policy) +
                     ", not a hammer.AttentionPolicy");
  AttentionPolicy::Ptr p = policy.cast<AttentionPolicy::Ptr>();
  if (dynamic_cast<PyAttentionPolicy*>(p.get()) == nullptr) return p;
  // The Core may outlive every Python reference to a Python policy.
  PyRef self(policy);
  return AttentionPolicy::Ptr(p.get(), [self, p](AttentionPolicy*) {});
}

std::vector<ResourceClaim> resourcesFromPython(const py::handle& resources) {
  std::vector<ResourceClaim> claims;
  if (resources.is_none()) return claims;
  for (const py::handle& r : resources) {
    if (py::isinstance<py::str>(r)) {
      claims.emplace_back(r.cast<std::string>());
      continue;
    }
    const py::tuple t = py::reinterpret_borrow<py::tuple>(py::tuple(py::reinterpret_borrow<py::object>(r)));
    if (t.size() != 2) throw UsageError("a resource claim is a name or a (name, amount) pair");
    claims.emplace_back(t[0].cast<std::string>(), t[1].cast<double>());
  }
  return claims;
}

void defineAttention(py::module_& m) {
  py::class_<AttentionRequest>(m, "AttentionRequest",
                               "What the attention policy knows of one pair's request.")
      .def(py::init<>())
      .def_readwrite("pair", &AttentionRequest::pair, "Registration index (Core.pairs() order).")
      .def_readwrite("confidence", &AttentionRequest::confidence, "As of the last completed step.")
      .def_readwrite("evaluations", &AttentionRequest::evaluations)
      .def_readwrite("lastChange", &AttentionRequest::lastChange)
      .def_readwrite("idleSteps", &AttentionRequest::idleSteps)
      .def_readwrite("neverRan", &AttentionRequest::neverRan)
      .def_readwrite("amount", &AttentionRequest::amount)
      .def_readwrite("saliency", &AttentionRequest::saliency)
      .def("__repr__", [](const AttentionRequest& r) {
        return "AttentionRequest(pair=" + std::to_string(r.pair) +
               ", confidence=" + format::fixed(r.confidence, 6) +
               ", saliency=" + format::fixed(r.saliency, 6) + ")";
      });
  m.def("confidenceSaliency", &confidenceSaliency, "request"_a,
        "The pair's confidence (the paper's saliency).");
  m.def("meanConfidenceSaliency", &meanConfidenceSaliency, "request"_a,
        "confidence / evaluations; +inf for a pair never evaluated since its reset.");
  m.def("recentConfidenceSaliency", &recentConfidenceSaliency, "request"_a,
        "The confidence change of the last evaluation; +inf if none since the reset.");

  py::class_<AttentionPolicy, PyAttentionPolicy, boost::shared_ptr<AttentionPolicy>>(
      m, "AttentionPolicy",
      "Decides each step which requesters of each resource run. Subclass it in Python: grant(resource, "
      "requests) returns the indices of the requests granted (requests are sorted by decreasing "
      "saliency); saliency(request) may be overridden (default: the confidence). Called on the stepping "
      "thread with the GIL taken; an exception is reported as a ModelError (stage Attention) and that step "
      "runs every pair.")
      .def(py::init<>())
      .def("saliency", &AttentionPolicy::saliency, "request"_a);
  py::class_<TopKAttention, AttentionPolicy, boost::shared_ptr<TopKAttention>>(
      m, "TopKAttention",
      "Grants each resource to its k most salient requesters (explore of them to the idlest).")
      .def(py::init([m](std::size_t k, const py::object& saliency, std::size_t explore) {
             return boost::make_shared<TopKAttention>(k, saliencyFromPython(saliency, m), explore);
           }),
           "k"_a, "saliency"_a = py::none(), "explore"_a = 0,
           "saliency: confidenceSaliency (None), meanConfidenceSaliency, recentConfidenceSaliency (C++, no "
           "GIL) "
           "or any callable f(AttentionRequest) -> float.")
      .def(
          "set",
          [](TopKAttention& a, const std::string& resource, std::size_t k) -> TopKAttention& {
            return a.set(resource, k);
          },
          "resource"_a, "k"_a, py::return_value_policy::reference_internal, "Sets k for one resource.")
      .def("k", &TopKAttention::k, "resource"_a);
  py::class_<BudgetAttention, AttentionPolicy, boost::shared_ptr<BudgetAttention>>(
      m, "BudgetAttention",
      "Grants each resource, in order of saliency, to every requester whose amount still fits its budget.")
      .def(py::init([m](double budget, const py::object& saliency) {
             return boost::make_shared<BudgetAttention>(budget, saliencyFromPython(saliency, m));
           }),
           "budget"_a, "saliency"_a = py::none())
      .def(
          "set",
          [](BudgetAttention& a, const std::string& resource, double budget) -> BudgetAttention& {
            return a.set(resource, budget);
          },
          "resource"_a, "budget"_a, py::return_value_policy::reference_internal,
          "Sets one resource's budget.")
      .def("budget", &BudgetAttention::budget, "resource"_a);
}

}  // namespace python
}  // namespace HAMMER
