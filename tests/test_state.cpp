#include <gtest/gtest.h>

#include <future>
#include <string>
#include <vector>

#include <hammer/state.hpp>

using namespace HAMMER;

TEST(State, PutGetHasNamesSize) {
  State::Ptr state = State::make();
  EXPECT_TRUE(state->empty());
  state->put<double>("x", 1.5);
  state->put("label", std::string("rest"));
  state->put("joints", std::vector<int>{1, 2, 3});
  EXPECT_EQ(state->size(), 3u);
  EXPECT_TRUE(state->has("x"));
  EXPECT_FALSE(state->has("y"));
  EXPECT_EQ(state->get<double>("x"), 1.5);
  EXPECT_EQ(state->get<std::string>("label"), "rest");
  EXPECT_EQ(state->get<std::vector<int>>("joints").size(), 3u);
  EXPECT_EQ(state->names(), (StringVector{"x", "label", "joints"}));
}

TEST(State, PutReplacesAndKeepsOrder) {
  State state;
  state.put<double>("a", 1.0);
  state.put<double>("b", 2.0);
  state.put<double>("a", 3.0);
  EXPECT_EQ(state.get<double>("a"), 3.0);
  EXPECT_EQ(state.names(), (StringVector{"a", "b"}));
  state.put<int>("a", 7);  // another type replaces the value
  EXPECT_EQ(state.get<int>("a"), 7);
  EXPECT_EQ(state.find<double>("a"), nullptr);
}

TEST(State, MissingAspectNamesTheAspect) {
  State state;
  state.put<double>("x", 1.0);
  try {
    state.get<double>("elbow");
    FAIL() << "expected MissingAspectError";
  } catch (const MissingAspectError& e) {
    EXPECT_EQ(e.aspect(), "elbow");
    EXPECT_NE(std::string(e.what()).find("'elbow'"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("State"), std::string::npos);
  }
  Signals signals;
  try {
    signals.get<double>(AspectKey("vx"));
    FAIL() << "expected MissingAspectError";
  } catch (const MissingAspectError& e) {
    EXPECT_NE(std::string(e.what()).find("Signals"), std::string::npos);
  }
}

TEST(State, WrongTypeNamesAspectAndBothTypes) {
  State state;
  state.put("joints", std::vector<double>{1.0});
  try {
    state.get<int>("joints");
    FAIL() << "expected AspectTypeError";
  } catch (const AspectTypeError& e) {
    EXPECT_EQ(e.aspect(), "joints");
    EXPECT_EQ(e.storedType(), "std::vector<double, std::allocator<double> >");
    EXPECT_EQ(e.requestedType(), "int");
    const std::string what = e.what();
    EXPECT_NE(what.find("joints"), std::string::npos);
    EXPECT_NE(what.find("std::vector<double"), std::string::npos);
    EXPECT_NE(what.find("'int'"), std::string::npos);
  }
}

TEST(State, FindNeverThrows) {
  State state;
  state.put<double>("x", 2.0);
  ASSERT_NE(state.find<double>("x"), nullptr);
  EXPECT_EQ(*state.find<double>("x"), 2.0);
  EXPECT_EQ(state.find<int>("x"), nullptr);
  EXPECT_EQ(state.find<double>("nope"), nullptr);
}

TEST(State, KeyAndStringAccessAgree) {
  const AspectKey key("shoulder");
  State state;
  state.put(key, 0.25);
  EXPECT_EQ(state.get<double>("shoulder"), 0.25);
  state.put<double>("shoulder", 0.5);
  EXPECT_EQ(state.get<double>(key), 0.5);
  EXPECT_TRUE(state.has(key));
}

TEST(State, SameTypePutAssignsInPlace) {
  State state;
  state.put<double>("x", 1.0);
  const double* before = state.find<double>("x");
  state.put<double>("x", 2.0);
  EXPECT_EQ(state.find<double>("x"), before);
  EXPECT_EQ(*before, 2.0);
}

TEST(State, CopyIsDeepAndIndependent) {
  State a;
  a.put<double>("x", 1.0);
  State b = a;
  b.put<double>("x", 2.0);
  EXPECT_EQ(a.get<double>("x"), 1.0);
  EXPECT_EQ(b.get<double>("x"), 2.0);
  // Values copied from another dictionary still type-check (cache not copied).
  EXPECT_THROW(b.get<float>("x"), AspectTypeError);
}

TEST(State, EraseAndClear) {
  State state;
  state.put<double>("a", 1.0);
  state.put<double>("b", 2.0);
  state.put<double>("c", 3.0);
  EXPECT_TRUE(state.erase("b"));
  EXPECT_FALSE(state.erase("b"));
  EXPECT_EQ(state.names(), (StringVector{"a", "c"}));
  EXPECT_EQ(state.get<double>("c"), 3.0);
  state.clear();
  EXPECT_TRUE(state.empty());
  EXPECT_FALSE(state.has("a"));
}

TEST(State, ManyAspectsUseRegistryLookup) {
  State state;
  for (int i = 0; i < 40; ++i) state.put<int>("many" + std::to_string(i), i);
  for (int i = 0; i < 40; ++i) EXPECT_EQ(state.get<int>("many" + std::to_string(i)), i);
  EXPECT_FALSE(state.has("many40"));
  EXPECT_FALSE(state.has("never-interned-name"));
}

TEST(State, ViewExposesExactlyTheBoundAspects) {
  State source;
  source.put<double>("a", 1.0);
  source.put<double>("b", 2.0);
  source.put<double>("c", 3.0);
  State view;
  const std::vector<std::uint32_t> ids{AspectKey("c").id(), AspectKey("a").id()};
  EXPECT_EQ(detail::ViewAccess::bindView(view, source, ids), detail::kNoAspect);
  EXPECT_TRUE(detail::ViewAccess::isView(view));
  EXPECT_EQ(view.size(), 2u);
  EXPECT_EQ(view.names(), (StringVector{"c", "a"}));
  EXPECT_EQ(view.get<double>("a"), 1.0);
  EXPECT_THROW(view.get<double>("b"), MissingAspectError);
  // The view shares storage: no value is copied.
  EXPECT_EQ(view.find<double>("c"), source.find<double>("c"));
  // A copy of a view owns its values.
  State copy = view;
  EXPECT_FALSE(detail::ViewAccess::isView(copy));
  EXPECT_EQ(copy.names(), (StringVector{"c", "a"}));
  EXPECT_EQ(copy.get<double>("c"), 3.0);
}

TEST(State, ViewReportsMissingAndRebinds) {
  State first;
  first.put<double>("a", 1.0);
  State second;
  second.put<double>("b", 5.0);
  second.put<double>("a", 4.0);
  State view;
  const std::vector<std::uint32_t> ids{AspectKey("a").id(), AspectKey("b").id()};
  EXPECT_EQ(detail::ViewAccess::bindView(view, first, ids), AspectKey("b").id());
  EXPECT_EQ(view.size(), 1u);
  EXPECT_EQ(detail::ViewAccess::bindView(view, second, ids), detail::kNoAspect);
  EXPECT_EQ(view.get<double>("a"), 4.0);
  EXPECT_EQ(view.get<double>("b"), 5.0);
}

TEST(State, PutOnAViewMaterialisesIt) {
  State source;
  source.put<double>("a", 1.0);
  State view;
  detail::ViewAccess::bindView(view, source, {AspectKey("a").id()});
  view.put<double>("z", 9.0);
  EXPECT_FALSE(detail::ViewAccess::isView(view));
  EXPECT_EQ(view.get<double>("a"), 1.0);
  EXPECT_FALSE(source.has("z"));
}

TEST(Signals, IsADistinctDictionary) {
  Signals::Ptr signals = Signals::make();
  signals->put<double>("vx", 1.0);
  EXPECT_EQ(signals->get<double>("vx"), 1.0);
  static_assert(!std::is_convertible<Signals*, State*>::value, "State and Signals must be distinct");
}

// A name given as a string literal, or as characters that change between
// calls, is resolved by the literal's address only while it holds that name.
TEST(State, LiteralNamesAreResolvedOnceAndChangedBuffersAreNotMistaken) {
  State::Ptr state = State::make();
  state->put<double>("x", 1.0);
  state->put<double>("y", 2.0);
  EXPECT_EQ(state->get<double>("x"), 1.0);
  EXPECT_TRUE(state->has("y"));
  EXPECT_EQ(*state->find<double>("y"), 2.0);
  char name[4] = "x";
  EXPECT_EQ(state->get<double>(name), 1.0);
  name[0] = 'y';  // same address, another name
  EXPECT_EQ(state->get<double>(name), 2.0);
  state->put<double>(name, 3.0);
  EXPECT_EQ(state->get<double>(std::string("y")), 3.0);
  name[0] = 'z';
  EXPECT_FALSE(state->has(name));
  EXPECT_EQ(state->find<double>(name), nullptr);
  EXPECT_THROW(state->get<double>(name), MissingAspectError);
  EXPECT_THROW(state->get<int>("x"), AspectTypeError);
}

// A lookup by name starts at the slot after the one the last lookup found:
// whatever the order of the reads (forward, backward, repeated, names that
// agree in length and last characters, names the dictionary lacks, after
// an erase or a rebinding), each one finds its own aspect or none.
TEST(State, LookupsByNameFindTheirAspectInAnyOrder) {
  const StringVector names{"xabc", "yabc", "angle1", "angle2", "angle10", "q"};
  State state;
  for (std::size_t i = 0; i < names.size(); ++i) state.put<double>(names[i], static_cast<double>(i));
  const auto expectAll = [&](const State& s, const std::vector<std::size_t>& order) {
    for (std::size_t i : order) {
      EXPECT_EQ(s.get<double>(names[i]), static_cast<double>(i)) << names[i];
      EXPECT_EQ(*s.find<double>(names[i]), static_cast<double>(i)) << names[i];
      EXPECT_TRUE(s.has(names[i])) << names[i];
    }
  };
  expectAll(state, {0, 1, 2, 3, 4, 5, 0, 1, 2, 3, 4, 5});
  expectAll(state, {5, 4, 3, 2, 1, 0, 5, 5, 3, 3, 1, 0});
  for (const std::string& absent : {std::string("zabc"), std::string("angle3"), std::string("")}) {
    EXPECT_FALSE(state.has(absent)) << absent;
    EXPECT_EQ(state.find<double>(absent), nullptr) << absent;
    EXPECT_THROW(state.get<double>(absent), MissingAspectError) << absent;
    expectAll(state, {1, 2});
  }
  // An erase moves the later slots down: the position the next lookup
  // tries now holds another name.
  state.get<double>(names[2]);
  EXPECT_TRUE(state.erase(names[0]));
  EXPECT_FALSE(state.has(names[0]));
  expectAll(state, {3, 1, 5, 2, 4});
  // A view is searched in its own order; rebound, it finds the new positions.
  State other;
  for (std::size_t i = names.size(); i > 1; --i)
    other.put<double>(names[i - 1], 10.0 + static_cast<double>(i - 1));
  State view;
  const std::vector<std::uint32_t> ids{AspectKey(names[4]).id(), AspectKey(names[1]).id(),
                                       AspectKey(names[3]).id()};
  ASSERT_EQ(detail::ViewAccess::bindView(view, state, ids), detail::kNoAspect);
  expectAll(view, {4, 1, 3, 4, 1, 3, 3, 1});
  EXPECT_FALSE(view.has(names[2]));
  ASSERT_EQ(detail::ViewAccess::bindView(view, other, ids), detail::kNoAspect);
  for (std::size_t i : {4, 1, 3, 1, 4}) EXPECT_EQ(view.get<double>(names[i]), 10.0 + static_cast<double>(i));
}

// Threads reading one State by name at the same time, each in its own
// order, move the same lookup hint: each still finds its own aspects.
TEST(State, ConcurrentLookupsByNameFindTheirAspects) {
  const StringVector names{"a0", "a1", "a2", "a3", "a4", "a5"};
  State::Ptr state = State::make();
  for (std::size_t i = 0; i < names.size(); ++i) state->put<double>(names[i], static_cast<double>(i));
  std::promise<void> start;
  std::shared_future<void> go = start.get_future().share();
  std::vector<std::future<std::size_t>> wrong;
  for (std::size_t t = 0; t < 4; ++t) {
    wrong.push_back(std::async(std::launch::async, [&, t] {
      go.wait();
      std::size_t mismatches = 0;
      for (std::size_t round = 0; round < 20000; ++round) {
        const std::size_t i = (t % 2 == 0 ? round : names.size() * 20000 - round) % names.size();
        if (state->get<double>(names[i]) != static_cast<double>(i)) ++mismatches;
      }
      return mismatches;
    }));
  }
  start.set_value();
  for (std::future<std::size_t>& result : wrong) EXPECT_EQ(result.get(), 0u);
}
