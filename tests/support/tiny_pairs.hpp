#pragma once

// Shared fakes for the Core tests: small pairs with an exact sequential
// reference, so tests can compare the Core's confidences bit for bit.

#include <cmath>
#include <string>
#include <vector>

#include <hammer/hammer.hpp>

namespace HAMMER {
namespace testing {

/** Names of the aspects the test States carry: a0 .. a{n-1}. */
inline std::string aspectName(std::size_t i) { return "a" + std::to_string(i); }

/** The State of step t: aspect i holds sin(0.01 t + i). */
inline State::Ptr makeState(std::size_t step, std::size_t aspects = 6) {
  State::Ptr state = State::make();
  for (std::size_t i = 0; i < aspects; ++i)
    state->put<double>(aspectName(i), std::sin(0.01 * static_cast<double>(step) + static_cast<double>(i)));
  return state;
}

/** Pair k subscribes to two aspects and steers them towards its own goal. */
struct TinyPairSpec {
  std::string name;
  std::vector<std::string> aspects;
  double goal;
};

inline TinyPairSpec tinySpec(std::size_t k, std::size_t aspects = 6) {
  return TinyPairSpec{"pair" + std::to_string(k),
                      {aspectName(k % aspects), aspectName((k + 1) % aspects)},
                      -1.0 + 2.0 * static_cast<double>(k % 7) / 6.0};
}

/** Prediction of one aspect: the current value moved halfway to the goal. */
inline double tinyPredict(double current, double goal) { return current + 0.5 * (goal - current); }

/** Registers the pair described by @p spec: inverse = goal - current, forward = current + 0.5 u. */
inline void registerTinyPair(Core& core, const TinyPairSpec& spec,
                             const PairOptions& options = PairOptions()) {
  const std::vector<std::string> aspects = spec.aspects;
  const double goal = spec.goal;
  InverseModel::Ptr inverse = SimpleInverseModel::make(
      spec.name, aspects, [aspects, goal](const State::KPtr& current, const State::KPtr&) {
        Signals::Ptr signals = Signals::make();
        for (const std::string& a : aspects) {
          const double x = current->get<double>(a);
          signals->put<double>(a, x);
          signals->put<double>("u_" + a, goal - x);
        }
        return signals;
      });
  ForwardModel::Ptr forward = SimpleForwardModel::make(spec.name, [aspects](const Signals::KPtr& signals) {
    State::Ptr prediction = State::make();
    for (const std::string& a : aspects)
      prediction->put<double>(a, signals->get<double>(a) + 0.5 * signals->get<double>("u_" + a));
    return prediction;
  });
  core.registerPair(inverse, forward, options);
}

/** Confidence change: minus the sum of absolute errors, over the actual State's aspects in order. */
inline double absoluteErrorConfidence(const std::string&, const State& actual, const State& predicted) {
  double sum = 0.0;
  for (const std::string& name : actual.names())
    sum += std::fabs(actual.get<double>(name) - predicted.get<double>(name));
  return -sum;
}

/**
 * The same computation as a plain loop: confidences after @p steps steps,
 * with the update rule c = decay * c + dc (PairOptions::decay).
 */
inline std::vector<double> tinyReference(const std::vector<TinyPairSpec>& specs, std::size_t steps,
                                         std::size_t aspects = 6, double decay = 1.0) {
  std::vector<double> confidence(specs.size(), 0.0);
  std::vector<std::vector<double>> prediction(specs.size());
  for (std::size_t t = 0; t < steps; ++t) {
    std::vector<double> value(aspects);
    for (std::size_t i = 0; i < aspects; ++i)
      value[i] = std::sin(0.01 * static_cast<double>(t) + static_cast<double>(i));
    for (std::size_t k = 0; k < specs.size(); ++k) {
      std::vector<double> current;
      for (const std::string& a : specs[k].aspects) current.push_back(value[std::stoul(a.substr(1))]);
      if (!prediction[k].empty()) {
        double sum = 0.0;
        for (std::size_t j = 0; j < current.size(); ++j) sum += std::fabs(current[j] - prediction[k][j]);
        confidence[k] = decay * confidence[k] + -sum;
      }
      prediction[k].clear();
      for (double x : current) prediction[k].push_back(tinyPredict(x, specs[k].goal));
    }
  }
  return confidence;
}

}  // namespace testing
}  // namespace HAMMER
