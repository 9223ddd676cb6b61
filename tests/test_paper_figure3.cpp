// The usage shown in the paper's Figure 3 (Sarabia, Ros, Demiris, Humanoids
// 2011): a memoryless inverse and forward function made into a pair with
// SimpleInverseModel::make / SimpleForwardModel::make, registered with the
// Core, fed a State, and read back as a confidence.
//
// Two programs: PaperFigure3.InThePapersForm keeps the listing's form --
// int aspects, free functions named inverseModelFunction and
// forwardModelFunction passed by address, a StringVector filled with
// push_back -- so that a reader of the paper finds that code compiling as
// it stands; PaperFigure3.CompilesAndRuns is the reconstruction the README
// shows (double aspects, a target), the listing's typos fixed.

#include <gtest/gtest.h>

#include <cmath>

#include <hammer/hammer.hpp>

using namespace HAMMER;

namespace {

Signals::KPtr inverseFunction(const State::KPtr& current, const State::KPtr& target) {
  const double x = current->get<double>("x");
  const double goal = target ? target->get<double>("x") : 0.0;
  Signals::Ptr signals = Signals::make();
  signals->put<double>("x", x);
  signals->put<double>("vx", goal - x);
  return signals;
}

State::KPtr forwardFunction(const Signals::KPtr& signals) {
  State::Ptr prediction = State::make();
  prediction->put<double>("x", signals->get<double>("x") + 0.5 * signals->get<double>("vx"));
  return prediction;
}

double confidenceFunction(const std::string&, const State& actual, const State& predicted) {
  return 1.0 - std::fabs(actual.get<double>("x") - predicted.get<double>("x"));
}

// The listing's form: int aspects and plain functions.
Signals::KPtr inverseModelFunction(const State::KPtr& state, const State::KPtr& target) {
  int position = state->get<int>("position");
  int goal = target->get<int>("position");
  Signals::Ptr signals = Signals::make();
  signals->put<int>("position", position);
  signals->put<int>("step", goal > position ? 1 : (goal < position ? -1 : 0));
  return signals;
}

State::KPtr forwardModelFunction(const Signals::KPtr& signals) {
  State::Ptr state = State::make();
  state->put<int>("position", signals->get<int>("position") + signals->get<int>("step"));
  return state;
}

double confidenceModelFunction(const std::string& /*pair*/, const State& actual, const State& predicted) {
  return actual.get<int>("position") == predicted.get<int>("position") ? 1.0 : 0.0;
}

}  // namespace

TEST(PaperFigure3, InThePapersForm) {
  StringVector aspects;
  aspects.push_back("position");
  InverseModel::Ptr inverseModel = SimpleInverseModel::make("walk", aspects, &inverseModelFunction);
  ForwardModel::Ptr forwardModel = SimpleForwardModel::make("walk", &forwardModelFunction);

  Core::Ptr core = Core::make();
  core->registerPair(inverseModel, forwardModel);
  core->setConfidenceFunction(&confidenceModelFunction);

  State::Ptr target = State::make();
  target->put<int>("position", 10);
  // Someone walking towards 10 one unit per step, then stopping there: every
  // prediction after the first step is right.
  for (int position = 4; position <= 12; ++position) {
    State::Ptr state = State::make();
    state->put<int>("position", position < 10 ? position : 10);
    core->update(state, target);
  }
  core->wait();
  EXPECT_EQ(core->confidences()["walk"], 8.0);

  // The int aspect is an int: asking for a double names the aspect and both types.
  State::Ptr state = State::make();
  state->put<int>("position", 3);
  try {
    static_cast<void>(state->get<double>("position"));
    FAIL() << "get<double> of an int aspect did not throw";
  } catch (const AspectTypeError& e) {
    EXPECT_EQ(e.aspect(), "position");
    EXPECT_EQ(e.storedType(), "int");
    EXPECT_EQ(e.requestedType(), "double");
  }
}

TEST(PaperFigure3, CompilesAndRuns) {
  StringVector aspects;
  aspects.push_back("x");

  InverseModel::Ptr inverse = SimpleInverseModel::make("approach", aspects, inverseFunction);
  ForwardModel::Ptr forward = SimpleForwardModel::make("approach", forwardFunction);

  Core::Ptr core = Core::make();
  core->registerPair(inverse, forward);
  core->setConfidenceFunction(confidenceFunction);

  State::Ptr target = State::make();
  target->put<double>("x", 1.0);
  for (int t = 0; t <= 4; ++t) {
    State::Ptr state = State::make();
    state->put<double>("x", 1.0 - std::pow(0.5, t));  // the person does approach the target
    core->update(state, target);
  }
  core->wait();  // "wait until all pairs have finished"

  // Four evaluated steps, each predicted exactly: confidence 4.
  EXPECT_DOUBLE_EQ(core->confidences()["approach"], 4.0);
}
