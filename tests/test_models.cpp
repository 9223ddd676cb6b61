#include <gtest/gtest.h>

#include <functional>

#include <hammer/hammer.hpp>

using namespace HAMMER;

namespace {

Signals::KPtr plainInverse(const State::KPtr& current, const State::KPtr&) {
  Signals::Ptr s = Signals::make();
  s->put<double>("v", current->get<double>("x") * 2.0);
  return s;
}

State::KPtr plainForward(const Signals::KPtr& signals) {
  State::Ptr s = State::make();
  s->put<double>("x", signals->get<double>("v"));
  return s;
}

// A model with memory: counts its calls.
class CountingInverse : public InverseModel {
 public:
  CountingInverse() : InverseModel("counting", StringVector{"x"}) {}
  int calls = 0;

 protected:
  Signals::KPtr execute(const State::KPtr&, const State::KPtr&, const ConfidenceMap&) override {
    ++calls;
    Signals::Ptr s = Signals::make();
    s->put<int>("calls", calls);
    return s;
  }
};

class NullForward : public ForwardModel {
 public:
  NullForward() : ForwardModel("null") {}

 protected:
  State::KPtr execute(const Signals::KPtr&) override { return State::KPtr(); }
};

}  // namespace

TEST(Models, SimpleModelsAcceptFunctionsLambdasAndStdFunction) {
  State::Ptr state = State::make();
  state->put<double>("x", 3.0);

  InverseModel::Ptr fromFunction = SimpleInverseModel::make("f", StringVector{"x"}, plainInverse);
  InverseModel::Ptr fromLambda = SimpleInverseModel::make(
      "l", StringVector{"x"}, [](const State::KPtr& c, const State::KPtr&) { return plainInverse(c, c); });
  std::function<Signals::KPtr(const State::KPtr&, const State::KPtr&)> std_f = plainInverse;
  InverseModel::Ptr fromStd = SimpleInverseModel::make("s", StringVector{"x"}, std_f);

  const ConfidenceMap none;
  for (const InverseModel::Ptr& model : {fromFunction, fromLambda, fromStd})
    EXPECT_EQ(model->compute(state, State::KPtr(), none)->get<double>("v"), 6.0);

  ForwardModel::Ptr forward = SimpleForwardModel::make("f", plainForward);
  EXPECT_EQ(forward->compute(fromFunction->compute(state, state, none))->get<double>("x"), 6.0);
  EXPECT_EQ(fromFunction->name(), "f");
  EXPECT_EQ(fromFunction->subscriptions(), StringVector{"x"});
  EXPECT_TRUE(fromFunction->dependencies().empty());
}

TEST(Models, DependentModelReceivesConfidences) {
  InverseModel::Ptr model =
      SimpleInverseModel::make("top", StringVector{}, StringVector{"a", "b"},
                               [](const State::KPtr&, const State::KPtr&, const ConfidenceMap& deps) {
                                 Signals::Ptr s = Signals::make();
                                 s->put<double>("sum", deps.at("a") + deps.at("b"));
                                 return s;
                               });
  EXPECT_EQ(model->dependencies(), (StringVector{"a", "b"}));
  const ConfidenceMap deps{{"a", 1.0}, {"b", 2.5}};
  EXPECT_EQ(model->compute(State::make(), State::KPtr(), deps)->get<double>("sum"), 3.5);
}

TEST(Models, SubclassWithMemory) {
  CountingInverse model;
  const ConfidenceMap none;
  model.compute(State::make(), State::KPtr(), none);
  EXPECT_EQ(model.compute(State::make(), State::KPtr(), none)->get<int>("calls"), 2);
}

TEST(Models, InvalidDefinitionsAreRegistrationErrors) {
  EXPECT_THROW(SimpleInverseModel::make("", StringVector{}, plainInverse), RegistrationError);
  EXPECT_THROW(SimpleInverseModel::make("a", StringVector{"x", "x"}, plainInverse), RegistrationError);
  EXPECT_THROW(SimpleInverseModel::make("a", StringVector{""}, plainInverse), RegistrationError);
  EXPECT_THROW(SimpleInverseModel::make("a", StringVector{}, StringVector{"a"},
                                        SimpleInverseModel::DependentFunction(
                                            [](const State::KPtr& c, const State::KPtr&,
                                               const ConfidenceMap&) { return plainInverse(c, c); })),
               RegistrationError);
  EXPECT_THROW(SimpleInverseModel::make("a", StringVector{}, SimpleInverseModel::Function()),
               RegistrationError);
  EXPECT_THROW(SimpleForwardModel::make("", plainForward), RegistrationError);
  EXPECT_THROW(SimpleForwardModel::make("f", SimpleForwardModel::Function()), RegistrationError);
}

TEST(Models, NullResultsAreUsageErrors) {
  InverseModel::Ptr model = SimpleInverseModel::make(
      "nil", StringVector{}, [](const State::KPtr&, const State::KPtr&) { return Signals::KPtr(); });
  EXPECT_THROW(model->compute(State::make(), State::KPtr(), ConfidenceMap()), UsageError);
  NullForward forward;
  EXPECT_THROW(forward.compute(Signals::make()), UsageError);
}

TEST(Models, RecycledStateReusesOnlyWhenUnshared) {
  State::Ptr buffer;
  State::Ptr first = ForwardModel::recycledState(buffer);
  ASSERT_TRUE(first);
  const State* address = first.get();
  first.reset();  // only the buffer holds it now
  EXPECT_EQ(ForwardModel::recycledState(buffer).get(), address);
  State::KPtr kept = buffer;  // somebody keeps last step's prediction
  EXPECT_NE(ForwardModel::recycledState(buffer).get(), address);
  EXPECT_EQ(kept.get(), address);
}
