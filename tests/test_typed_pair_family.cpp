// TypedPairFamily: a family of K members computes what K typed pairs
// compute (bit for bit, for 1, 2 and 4 threads, split over chunks), and
// each member stays a pair: it fails alone on a missing, mistyped or
// non-finite value, attention skips it alone, it depends and is depended on.

#include <gtest/gtest.h>

#include <algorithm>
#include <boost/make_shared.hpp>
#include <cmath>
#include <limits>
#include <mutex>
#include <string>
#include <vector>

#include <hammer/hammer.hpp>

#include "support/threads.hpp"
#include "support/tiny_pairs.hpp"
#include "support/typed_tiny.hpp"

using namespace HAMMER;
using namespace HAMMER::testing;

namespace {

StringVector namesOf(const std::vector<TinyPairSpec>& specs) {
  StringVector names;
  for (const TinyPairSpec& spec : specs) names.push_back(spec.name);
  return names;
}

StringVector column(const std::vector<TinyPairSpec>& specs, std::size_t j) {
  StringVector aspects;
  for (const TinyPairSpec& spec : specs) aspects.push_back(spec.aspects[j]);
  return aspects;
}

/** The same pairs as one family: two columns of aspects, two of commands, one goal per member. */
class TinyFamily : public TypedPairFamily {
 public:
  explicit TinyFamily(const std::vector<TinyPairSpec>& specs,
                      const std::vector<StringVector>& dependencies = std::vector<StringVector>())
      : TypedPairFamily(namesOf(specs), dependencies),
        x0_(subscribe<double>(column(specs, 0))),
        x1_(subscribe<double>(column(specs, 1))),
        u0_(command<double>("u0")),
        u1_(command<double>("u1")) {
    seenDependencies.resize(specs.size());
    confidenceRuns.assign(specs.size(), 2);
    inverseRuns.assign(specs.size(), 2);
    forwardRuns.assign(specs.size(), 2);
    for (const TinyPairSpec& spec : specs) goals_.push_back(spec.goal);
  }
  bool throwInInverse = false;
  std::vector<std::vector<double>> seenDependencies;  // per member
  // Per member, FamilyView::runs() in the last call of each stage (2: not called).
  std::vector<char> confidenceRuns, inverseRuns, forwardRuns;
  void forgetRuns() {
    for (std::vector<char>* runs : {&confidenceRuns, &inverseRuns, &forwardRuns})
      std::fill(runs->begin(), runs->end(), 2);
  }

 protected:
  void inverse(const FamilyView& current, const FamilyView*, const FamilyDependencies& dependencies,
               const FamilyCommands& out) override {
    if (throwInInverse) throw std::runtime_error("the family's inverse model failed");
    const double* goal = goals_.data() + current.first();
    const double* x0 = current[x0_];
    const double* x1 = current[x1_];
    double* u0 = out[u0_];
    double* u1 = out[u1_];
    for (std::size_t i = 0; i < current.size(); ++i) {
      inverseRuns[current.first() + i] = current.runs(i) ? 1 : 0;
      u0[i] = goal[i] - x0[i];
      u1[i] = goal[i] - x1[i];
      std::vector<double>& seen = seenDependencies[current.first() + i];
      seen.assign(dependencies.size(i), 0.0);
      for (std::size_t d = 0; d < dependencies.size(i); ++d) seen[d] = dependencies(i, d);
    }
  }
  void forward(const FamilyView& current, const FamilyCommands& in, const FamilyPrediction& next) override {
    for (std::size_t i = 0; i < current.size(); ++i) {
      forwardRuns[current.first() + i] = current.runs(i) ? 1 : 0;
      next[x0_][i] = current[x0_][i] + 0.5 * in[u0_][i];
      next[x1_][i] = current[x1_][i] + 0.5 * in[u1_][i];
    }
  }
  void confidence(const FamilyView& actual, const FamilyView& predicted, double* changes) override {
    const double* a0 = actual[x0_];
    const double* a1 = actual[x1_];
    const double* p0 = predicted[x0_];
    const double* p1 = predicted[x1_];
    for (std::size_t i = 0; i < actual.size(); ++i) {
      confidenceRuns[actual.first() + i] = actual.runs(i) && predicted.runs(i) ? 1 : 0;
      double sum = 0.0;
      sum += std::fabs(a0[i] - p0[i]);
      sum += std::fabs(a1[i] - p1[i]);
      changes[i] = -sum;
    }
  }

 private:
  FamilyAspect<double> x0_;
  FamilyAspect<double> x1_;
  FamilyCommand<double> u0_;
  FamilyCommand<double> u1_;
  std::vector<double> goals_;
};

std::vector<TinyPairSpec> specsOf(std::size_t count) {
  std::vector<TinyPairSpec> specs;
  for (std::size_t k = 0; k < count; ++k) specs.push_back(tinySpec(k));
  return specs;
}

/** Every error a Core reports, by pair name (the handler runs on a Core thread). */
struct ErrorLog {
  std::mutex mutex;
  std::vector<std::string> pairs;
  std::vector<std::exception_ptr> originals;  // null for a NonFiniteConfidenceError, which is its own
  std::vector<bool> nonFinite;
  void attach(Core& core) {
    core.setErrorHandler([this](const ModelError& error) {
      std::lock_guard<std::mutex> lock(mutex);
      pairs.push_back(error.pair());
      originals.push_back(error.original());
      nonFinite.push_back(dynamic_cast<const NonFiniteConfidenceError*>(&error) != nullptr);
    });
  }
};

class Families : public ThreadsTest {
 protected:
  // Runs @p specs as one family and as typed pairs over @p steps States:
  // both must end with tinyReference()'s confidences, bit for bit.
  void expectFamilyEqualsTypedPairs(const std::vector<TinyPairSpec>& specs, std::size_t steps) const {
    Core::Ptr family = makeCore();
    Core::Ptr typed = makeCore();
    family->registerFamily(boost::make_shared<TinyFamily>(specs));
    for (const TinyPairSpec& spec : specs) typed->registerPair(boost::make_shared<TypedTiny>(spec));
    EXPECT_EQ(family->pairCount(), specs.size());
    EXPECT_EQ(family->pairs(), typed->pairs());
    for (std::size_t t = 0; t < steps; ++t) {
      const State::Ptr state = makeState(t);
      family->step(state);
      typed->step(state);
    }
    const std::vector<double> reference = tinyReference(specs, steps);
    std::vector<double> a;
    std::vector<double> b;
    family->confidences(a);
    typed->confidences(b);
    for (std::size_t k = 0; k < specs.size(); ++k) {
      EXPECT_EQ(a[k], reference[k]) << specs[k].name;
      EXPECT_EQ(a[k], b[k]) << specs[k].name;
    }
  }
  Core::Ptr makeCore(bool publish = false) const {
    CoreOptions options = poolOptions();  // every level on the pool: the family is split
    options.publishOutputs = publish;
    return Core::make(options);
  }
};

HAMMER_INSTANTIATE_THREADS(Families);

TEST_P(Families, SameConfidencesAsTypedPairsBitForBit) { expectFamilyEqualsTypedPairs(specsOf(300), 30); }

// The Core gathers a column whose members repeat a pattern of aspects (the
// same aspect for all, or one every few members) by index only for its
// first members and copies the rest forward; a column without a pattern
// member by member. Either way, split over the threads' chunks at any
// member, the family computes what its members as typed pairs compute.
TEST_P(Families, ColumnsWithAndWithoutAPatternOfAspectsGiveTheTypedPairsConfidences) {
  const std::size_t members = 700;
  const std::size_t steps = 12;
  std::uint64_t seed = 12345;
  const auto irregular = [&seed]() {
    seed = seed * 6364136223846793005ull + 1442695040888963407ull;
    return 3 + static_cast<std::size_t>(seed >> 33) % 3;
  };
  // Columns 0 and 1: the same aspect for all and period 5; no pattern and period 1, then period 3.
  std::vector<std::vector<TinyPairSpec>> layouts(2);
  for (std::size_t k = 0; k < members; ++k) {
    TinyPairSpec spec = tinySpec(k);
    spec.aspects = {aspectName(5), aspectName(k % 5)};
    layouts[0].push_back(spec);
    spec.aspects = {aspectName(irregular()), aspectName(k < 350 ? 0 : k % 3)};
    layouts[1].push_back(spec);
  }
  for (const std::vector<TinyPairSpec>& specs : layouts) expectFamilyEqualsTypedPairs(specs, steps);
}

// A missing aspect fails the members that read it, a mistyped one likewise,
// a non-finite value the members whose change it makes non-finite: each
// alone, with its own error, exactly as the same typed pairs fail.
TEST_P(Families, AMemberFailsAloneOnMissingMistypedOrNonFiniteValues) {
  const std::vector<TinyPairSpec> specs = specsOf(12);
  Core::Ptr family = makeCore();
  Core::Ptr typed = makeCore();
  ErrorLog familyErrors;
  ErrorLog typedErrors;
  familyErrors.attach(*family);
  typedErrors.attach(*typed);
  family->registerFamily(boost::make_shared<TinyFamily>(specs));
  for (const TinyPairSpec& spec : specs) typed->registerPair(boost::make_shared<TypedTiny>(spec));

  std::vector<State::Ptr> inputs;
  for (std::size_t t = 0; t < 3; ++t) inputs.push_back(makeState(t));
  State::Ptr missing = State::make();    // a3 missing
  State::Ptr wrong = State::make();      // a4 an int
  State::Ptr nonFinite = State::make();  // a5 NaN
  for (std::size_t i = 0; i < 6; ++i) {
    const double value = std::sin(0.03 + static_cast<double>(i));
    if (i != 3) missing->put<double>(aspectName(i), value);
    if (i == 4) {
      wrong->put<int>(aspectName(i), 4);
    } else {
      wrong->put<double>(aspectName(i), value);
    }
    nonFinite->put<double>(aspectName(i), i == 5 ? std::numeric_limits<double>::quiet_NaN() : value);
  }
  for (const State::Ptr& state :
       {inputs[0], inputs[1], missing, inputs[2], wrong, inputs[0], nonFinite, inputs[1], inputs[2]}) {
    bool familyThrew = false;
    bool typedThrew = false;
    try {
      family->step(state);
    } catch (const ModelError&) {
      familyThrew = true;
    }
    try {
      typed->step(state);
    } catch (const ModelError&) {
      typedThrew = true;
    }
    EXPECT_EQ(familyThrew, typedThrew);
  }
  // Members 2, 3 read a3 (pair k reads a(k mod 6) and a(k+1 mod 6)), 3, 4 a4, 4, 5 a5.
  EXPECT_EQ(familyErrors.pairs, typedErrors.pairs);
  const std::vector<std::string> expected{"pair2", "pair3",  "pair8", "pair9", "pair3",  "pair4",
                                          "pair9", "pair10", "pair4", "pair5", "pair10", "pair11"};
  EXPECT_EQ(familyErrors.pairs, expected);
  ASSERT_EQ(familyErrors.originals.size(), expected.size());
  EXPECT_THROW(std::rethrow_exception(familyErrors.originals[0]), MissingAspectError);
  EXPECT_THROW(std::rethrow_exception(familyErrors.originals[4]), AspectTypeError);
  EXPECT_TRUE(familyErrors.nonFinite[8]);
  EXPECT_FALSE(familyErrors.nonFinite[0]);
  std::vector<double> a;
  std::vector<double> b;
  family->confidences(a);
  typed->confidences(b);
  EXPECT_EQ(a, b);
  // The members that never failed have evaluated every step but their first.
  const std::vector<double> reference = tinyReference({specs[0]}, 1);
  EXPECT_NE(a[0], reference[0]);
}

// Attention skips a member alone: it keeps its confidence and pending
// prediction, and its status says so; the others run, as typed pairs would.
TEST_P(Families, AttentionSkipsAMemberAlone) {
  const std::vector<TinyPairSpec> specs = specsOf(6);
  Core::Ptr family = makeCore(true);
  Core::Ptr typed = makeCore(true);
  std::vector<PairOptions> options(specs.size());
  for (std::size_t m = 0; m < specs.size(); ++m)
    if (m % 2 == 1) options[m].resources = {ResourceClaim{"arm", 1.0}};
  family->registerFamily(boost::make_shared<TinyFamily>(specs), options);
  for (std::size_t m = 0; m < specs.size(); ++m)
    typed->registerPair(boost::make_shared<TypedTiny>(specs[m]), options[m]);
  // Grants the arm to the first request of the ranking only.
  struct GrantFirst : AttentionPolicy {
    void grant(const std::string&, const AttentionRequest*, std::size_t count, bool* granted) const override {
      if (count > 0) granted[0] = true;
    }
  };
  for (std::size_t t = 0; t < 4; ++t) {
    family->step(makeState(t));
    typed->step(makeState(t));
  }
  family->setAttention(boost::make_shared<GrantFirst>());
  typed->setAttention(boost::make_shared<GrantFirst>());
  std::size_t skipped = 0;
  for (std::size_t t = 4; t < 16; ++t) {
    family->step(makeState(t));
    typed->step(makeState(t));
    const std::vector<PairOutput> a = family->outputs();
    const std::vector<PairOutput> b = typed->outputs();
    for (std::size_t m = 0; m < specs.size(); ++m) {
      EXPECT_EQ(a[m].status, b[m].status) << m << " at step " << t;
      if (a[m].status == PairStatus::Skipped) ++skipped;
      EXPECT_FALSE(a[m].signals);
      EXPECT_FALSE(a[m].prediction);
    }
  }
  EXPECT_EQ(skipped, 2u * 12u);  // two of the three claimants each step
  std::vector<double> a;
  std::vector<double> b;
  family->confidences(a);
  typed->confidences(b);
  EXPECT_EQ(a, b);
}

// FamilyView::runs() tells a family with state of its own which members
// the Core runs: not those attention skips, nor those whose input failed,
// nor (from inverse() on) those whose confidence was refused.
TEST_P(Families, RunsSaysWhichMembersTheCoreRuns) {
  const std::vector<TinyPairSpec> specs = specsOf(12);
  Core::Ptr core = makeCore(true);
  core->setErrorHandler([](const ModelError&) {});
  std::vector<PairOptions> options(specs.size());
  for (std::size_t m = 0; m < specs.size(); ++m)
    if (m % 4 == 1) options[m].resources = {ResourceClaim{"arm", 1.0}};
  const boost::shared_ptr<TinyFamily> family = boost::make_shared<TinyFamily>(specs);
  core->registerFamily(family, options);
  const auto runs = [](const std::vector<char>& flags, std::size_t m) { return flags[m] == 1; };
  for (std::size_t t = 0; t < 3; ++t) core->step(makeState(t));
  for (std::size_t m = 0; m < specs.size(); ++m) {
    EXPECT_TRUE(runs(family->confidenceRuns, m) && runs(family->inverseRuns, m) &&
                runs(family->forwardRuns, m))
        << "member " << m << " runs when nothing stops it";
  }
  // a3 missing: members 2, 3, 8, 9 fail before any stage.
  State::Ptr missing = State::make();
  for (std::size_t i = 0; i < 6; ++i)
    if (i != 3) missing->put<double>(aspectName(i), std::sin(0.03 + static_cast<double>(i)));
  family->forgetRuns();
  EXPECT_THROW(core->step(missing), ModelError);
  for (std::size_t m = 0; m < specs.size(); ++m) {
    const bool failed = m == 2 || m == 3 || m == 8 || m == 9;
    EXPECT_EQ(runs(family->inverseRuns, m), !failed) << "member " << m;
    EXPECT_EQ(runs(family->forwardRuns, m), !failed) << "member " << m;
  }
  for (std::size_t t = 3; t < 5; ++t) core->step(makeState(t));
  // a5 NaN: the changes of members 4, 5, 10, 11 are refused after confidence().
  State::Ptr nonFinite = makeState(5);
  nonFinite->put<double>(aspectName(5), std::numeric_limits<double>::quiet_NaN());
  family->forgetRuns();
  EXPECT_THROW(core->step(nonFinite), ModelError);
  for (std::size_t m = 0; m < specs.size(); ++m) {
    const bool refused = m == 4 || m == 5 || m == 10 || m == 11;
    EXPECT_TRUE(runs(family->confidenceRuns, m)) << "member " << m;
    EXPECT_EQ(runs(family->inverseRuns, m), !refused) << "member " << m;
    EXPECT_EQ(runs(family->forwardRuns, m), !refused) << "member " << m;
  }
  // Attention grants the arm to the first claimant only.
  struct GrantFirst : AttentionPolicy {
    void grant(const std::string&, const AttentionRequest*, std::size_t count, bool* granted) const override {
      if (count > 0) granted[0] = true;
    }
  };
  core->setAttention(boost::make_shared<GrantFirst>());
  std::size_t skipped = 0;
  for (std::size_t t = 6; t < 10; ++t) {
    family->forgetRuns();
    core->step(makeState(t));
    const std::vector<PairOutput> out = core->outputs();
    for (std::size_t m = 0; m < specs.size(); ++m) {
      const bool ran = out[m].status == PairStatus::Ran;
      skipped += out[m].status == PairStatus::Skipped ? 1 : 0;
      // A skipped member is computed (if others of its call run) with runs() false, or not called.
      EXPECT_NE(family->inverseRuns[m], ran ? 0 : 1) << "member " << m << " at step " << t;
      EXPECT_NE(family->forwardRuns[m], ran ? 0 : 1) << "member " << m << " at step " << t;
    }
  }
  EXPECT_EQ(skipped, 2u * 4u);
}

TEST_P(Families, AThrowingFamilyFailsEachMemberByNameAndTheCoreGoesOn) {
  const std::vector<TinyPairSpec> specs = specsOf(5);
  Core::Ptr core = makeCore();
  ErrorLog errors;
  errors.attach(*core);
  auto family = boost::make_shared<TinyFamily>(specs);
  core->registerFamily(family);
  core->step(makeState(0));
  core->step(makeState(1));
  std::vector<double> before;
  core->confidences(before);
  family->throwInInverse = true;
  try {
    core->step(makeState(2));
    FAIL() << "no error";
  } catch (const ModelError& error) {
    EXPECT_EQ(error.pair(), "pair0");
    EXPECT_EQ(error.stage(), ModelError::Stage::Inverse);
    EXPECT_NE(error.message().find("the family's inverse model failed"), std::string::npos);
  }
  EXPECT_EQ(errors.pairs, namesOf(specs));
  // The step's evaluation was kept; the failed members hold no prediction,
  // so the next step leaves their confidences alone and the one after evaluates.
  std::vector<double> evaluated;
  core->confidences(evaluated);
  EXPECT_NE(evaluated, before);
  family->throwInInverse = false;
  core->step(makeState(3));
  std::vector<double> after;
  core->confidences(after);
  EXPECT_EQ(after, evaluated);
  core->step(makeState(4));
  core->confidences(after);
  for (std::size_t m = 0; m < specs.size(); ++m) EXPECT_NE(after[m], evaluated[m]);
}

TEST_P(Families, MembersDependAndAreDependedOn) {
  Core::Ptr core = makeCore();
  core->setConfidenceFunction(absoluteErrorConfidence);
  registerTinyPair(*core, tinySpec(10));
  core->registerPair(boost::make_shared<TypedTiny>(tinySpec(11)));
  // Member 0 depends on both, member 1 on none, member 2 on pair11.
  const std::vector<TinyPairSpec> specs{tinySpec(0), tinySpec(1), tinySpec(2)};
  auto family =
      boost::make_shared<TinyFamily>(specs, std::vector<StringVector>{{"pair10", "pair11"}, {}, {"pair11"}});
  core->registerFamily(family);
  auto top = boost::make_shared<TypedTiny>(tinySpec(3), StringVector{"pair1", "pair2"});
  core->registerPair(top);
  EXPECT_EQ(core->levels(), 3u);
  for (std::size_t t = 0; t < 6; ++t) core->step(makeState(t));
  EXPECT_EQ(family->seenDependencies[0],
            (std::vector<double>{core->confidence("pair10"), core->confidence("pair11")}));
  EXPECT_TRUE(family->seenDependencies[1].empty());
  EXPECT_EQ(family->seenDependencies[2], std::vector<double>{core->confidence("pair11")});
  EXPECT_EQ(top->seenDependencies,
            (std::vector<double>{core->confidence("pair1"), core->confidence("pair2")}));
  // Members evaluate as the same pairs alone would (the level they run in changes nothing).
  const std::vector<double> reference = tinyReference(specs, 6);
  for (std::size_t m = 0; m < specs.size(); ++m) EXPECT_EQ(core->confidence(specs[m].name), reference[m]);
  EXPECT_THROW(core->setConfidenceFunction("pair1", absoluteErrorConfidence), UsageError);
}

TEST_P(Families, AnExclusionGroupRunsTheFamilyAsOneUnit) {
  const std::vector<TinyPairSpec> specs = specsOf(64);
  Core::Ptr core = makeCore();
  PairOptions grouped;
  grouped.exclusionGroup = "arm";
  core->registerFamily(boost::make_shared<TinyFamily>(specs), grouped);
  for (std::size_t t = 0; t < 10; ++t) core->step(makeState(t));
  const std::vector<double> reference = tinyReference(specs, 10);
  std::vector<double> got;
  core->confidences(got);
  EXPECT_EQ(got, reference);
}

TEST(TypedPairFamily, RegistrationIsAllOrNone) {
  Core::Ptr core = Core::make();
  core->registerPair(boost::make_shared<TypedTiny>(tinySpec(3)));
  // pair3 is taken: no member of the family is registered.
  EXPECT_THROW(core->registerFamily(boost::make_shared<TinyFamily>(specsOf(5))), RegistrationError);
  EXPECT_EQ(core->pairCount(), 1u);
  EXPECT_THROW(core->registerFamily(TypedPairFamily::Ptr()), RegistrationError);
  const std::vector<TinyPairSpec> specs{tinySpec(0), tinySpec(1)};
  PairOptions withFunction;
  withFunction.confidence = absoluteErrorConfidence;
  EXPECT_THROW(core->registerFamily(boost::make_shared<TinyFamily>(specs), withFunction), RegistrationError);
  std::vector<PairOptions> differentGroups(2);
  differentGroups[1].exclusionGroup = "arm";
  EXPECT_THROW(core->registerFamily(boost::make_shared<TinyFamily>(specs), differentGroups),
               RegistrationError);
  EXPECT_THROW(core->registerFamily(boost::make_shared<TinyFamily>(specs), std::vector<PairOptions>(3)),
               RegistrationError);
  PairOptions blocking;
  blocking.blocking = true;
  EXPECT_THROW(core->registerFamily(boost::make_shared<TinyFamily>(specs), blocking), RegistrationError);
  EXPECT_THROW(
      core->registerFamily(boost::make_shared<TinyFamily>(specs, std::vector<StringVector>{{"nobody"}, {}})),
      RegistrationError);
  EXPECT_EQ(core->pairCount(), 1u);
  core->registerFamily(boost::make_shared<TinyFamily>(specs));
  EXPECT_EQ(core->pairCount(), 3u);
}

TEST(TypedPairFamily, DeclarationsAreChecked) {
  const std::vector<TinyPairSpec> specs{tinySpec(0), tinySpec(1)};
  // A member depending on another member, a repeated member, no member.
  EXPECT_THROW(TinyFamily(specs, std::vector<StringVector>{{"pair1"}, {}}), RegistrationError);
  EXPECT_THROW(TinyFamily(std::vector<TinyPairSpec>{tinySpec(0), tinySpec(0)}), RegistrationError);
  EXPECT_THROW(TinyFamily(std::vector<TinyPairSpec>{}), RegistrationError);
  // One list of dependencies per member.
  EXPECT_THROW(TinyFamily(specs, std::vector<StringVector>{{}}), RegistrationError);
  // The same aspect twice for one member.
  EXPECT_THROW(TinyFamily(std::vector<TinyPairSpec>{TinyPairSpec{"twice", {"a0", "a0"}, 0.0}}),
               RegistrationError);
  const TinyFamily family(specs);
  EXPECT_EQ(family.size(), 2u);
  EXPECT_EQ(family.subscriptions(1), (StringVector{"a1", "a2"}));
}

}  // namespace
