// The decision rule, the Macarena FSM and the dance model (paper, IV-B/C).

#include <gtest/gtest.h>

#include <future>
#include <vector>

#include <hammer/hammer.hpp>

#include <hammer/macarena/dance.hpp>
#include <hammer/macarena/macarena.hpp>

#include "support/threads.hpp"

using namespace HAMMER;
using HAMMER::testing::ThreadsTest;
using namespace HAMMER::macarena;

namespace {

typedef std::vector<Figure> Figures;

Figure fig(Pose l, Pose r) { return Figure{l, r}; }

const Pose R = Pose::Resting, E = Pose::Extended, C = Pose::Crossed, H = Pose::ToHead, P = Pose::ToHip;

// The choreography with every figure held @p hold decisions.
Figures dance(std::size_t hold = 2) {
  Figures f;
  for (const Figure& step : choreography()) f.insert(f.end(), hold, step);
  return f;
}

std::size_t completions(const Figures& figures, const FsmOptions& options = FsmOptions()) {
  MacarenaFsm fsm(options);
  std::size_t n = 0;
  for (const Figure& f : figures) n += fsm.feed(f) ? 1 : 0;
  EXPECT_EQ(fsm.completed(), n);
  return n;
}

Figures concat(std::initializer_list<Figures> parts) {
  Figures all;
  for (const Figures& p : parts) all.insert(all.end(), p.begin(), p.end());
  return all;
}

}  // namespace

TEST(Vocabulary, NamesAreStable) {
  EXPECT_STREQ(poseName(Pose::Resting), "resting");
  EXPECT_STREQ(poseName(Pose::ToHead), "to_head");
  EXPECT_STREQ(poseName(Pose::ToHip), "to_hip");
  EXPECT_EQ(pairName(Arm::Left, Pose::Extended), "left_extended");
  EXPECT_EQ(pairName(Arm::Right, Pose::ToHead), "right_to_head");
  ASSERT_EQ(allPairNames().size(), 10u);
  EXPECT_EQ(allPairNames()[0], "left_resting");
  EXPECT_EQ(allPairNames()[9], "right_to_hip");
  for (Pose p : kPoses) EXPECT_EQ(parsePose(poseName(p)), p);
  Pose p = Pose::Crossed;
  EXPECT_FALSE(tryParsePose("Resting", p));
  EXPECT_EQ(p, Pose::Crossed);
  EXPECT_THROW(parsePose("wave"), UsageError);
  EXPECT_EQ(toString(fig(R, E)), "(resting, extended)");
}

TEST(Fsm, AcceptsTheChoreography) {
  EXPECT_EQ(completions(dance(1)), 1u);
  EXPECT_EQ(completions(dance(2)), 1u);
  EXPECT_EQ(completions(dance(5)), 1u);
}

TEST(Fsm, StateFollowsTheFigures) {
  MacarenaFsm fsm;
  EXPECT_EQ(fsm.state(), -1);
  int expected = 0;
  for (const Figure& f : choreography()) {
    const bool done = fsm.feed(f);
    EXPECT_EQ(fsm.state(), expected);
    EXPECT_EQ(done, expected == 8);
    ++expected;
  }
}

TEST(Fsm, CountsEveryPerformanceOnce) {
  EXPECT_EQ(completions(concat({dance(2), dance(3), dance(2)})), 3u);
  // Staying on the hips does not count again.
  EXPECT_EQ(completions(concat({dance(2), Figures(10, fig(P, P))})), 1u);
}

TEST(Fsm, MayStartWithTheFirstMove) {
  Figures f = dance(2);
  f.erase(f.begin(), f.begin() + 2);  // no (resting, resting)
  EXPECT_EQ(completions(concat({Figures(3, fig(C, H)), f})), 1u);
}

TEST(Fsm, RejectsPartialDances) {
  for (std::size_t stop = 1; stop < 9; ++stop) {
    Figures partial;
    for (std::size_t i = 0; i < stop; ++i) partial.insert(partial.end(), 2, choreography()[i]);
    partial.insert(partial.end(), 4, fig(R, R));
    EXPECT_EQ(completions(partial), 0u) << "stopped before figure " << stop;
    // A partial dance followed by a complete one counts one.
    EXPECT_EQ(completions(concat({partial, dance(2)})), 1u) << "stopped before figure " << stop;
  }
}

TEST(Fsm, RejectsSwappedFigures) {
  for (std::size_t i = 1; i + 1 < 9; ++i) {
    Figures f;
    std::array<Figure, 9> steps = choreography();
    std::swap(steps[i], steps[i + 1]);
    for (const Figure& s : steps) f.insert(f.end(), 2, s);
    EXPECT_EQ(completions(f), 0u) << "figures " << i << " and " << i + 1 << " swapped";
  }
}

TEST(Fsm, RejectsSkippedFigures) {
  for (std::size_t skip = 2; skip < 9; ++skip) {
    Figures f;
    for (std::size_t i = 0; i < 9; ++i) {
      if (i != skip) f.insert(f.end(), 2, choreography()[i]);
    }
    EXPECT_EQ(completions(f), 0u) << "figure " << skip << " skipped";
  }
}

TEST(Fsm, RejectsTheReversedDanceAndTheLeftArmFirst) {
  Figures reversed;
  for (int i = 8; i >= 0; --i) reversed.insert(reversed.end(), 2, choreography()[i]);
  EXPECT_EQ(completions(reversed), 0u);
  // Mirror image: the left arm leads.
  Figures mirrored;
  for (const Figure& s : choreography()) mirrored.insert(mirrored.end(), 2, fig(s.right, s.left));
  EXPECT_EQ(completions(mirrored), 0u);
}

TEST(Fsm, ToleratesOneStrayDecisionByDefault) {
  Figures f = dance(2);
  f.insert(f.begin() + 7, fig(R, E));   // the right arm briefly seen extended in figure 3
  f.insert(f.begin() + 12, fig(C, R));  // one misrecognised interval
  EXPECT_EQ(completions(f), 1u);
  FsmOptions strict;
  strict.tolerance = 0;
  EXPECT_EQ(completions(f, strict), 0u);
  Figures g = dance(2);
  g.insert(g.begin() + 12, fig(C, R));
  EXPECT_EQ(completions(g), 1u);
  EXPECT_EQ(completions(g, strict), 0u);
  // Two stray decisions in a row exceed the default tolerance.
  Figures h = dance(2);
  h.insert(h.begin() + 12, 2, fig(C, R));
  EXPECT_EQ(completions(h), 0u);
  FsmOptions lenient;
  lenient.tolerance = 2;
  EXPECT_EQ(completions(h, lenient), 1u);
}

TEST(Fsm, ResetForgetsProgress) {
  MacarenaFsm fsm;
  for (std::size_t i = 0; i < 8; ++i) fsm.feed(choreography()[i]);
  fsm.reset();
  EXPECT_EQ(fsm.state(), -1);
  EXPECT_FALSE(fsm.feed(fig(P, P)));
  EXPECT_EQ(fsm.completed(), 0u);
}

TEST(IntervalRule, BestPoseTakesTheHighestConfidencePerArm) {
  ConfidenceMap c;
  for (const std::string& n : allPairNames()) c[n] = 1.0;
  c["left_crossed"] = 5.0;
  c["right_to_hip"] = 7.0;
  c["right_extended"] = 6.9;
  EXPECT_EQ(bestPose(c, Arm::Left), Pose::Crossed);
  EXPECT_EQ(bestPose(c, Arm::Right), Pose::ToHip);
  // Ties go to the first pose in kPoses.
  for (const std::string& n : allPairNames()) c[n] = 2.0;
  EXPECT_EQ(bestPose(c, Arm::Left), Pose::Resting);
  c.erase("left_to_head");
  EXPECT_THROW(bestPose(c, Arm::Left), UsageError);
  EXPECT_EQ(bestPose(c, Arm::Right), Pose::Resting);
}

using Close = IntervalClock::Close;

TEST(IntervalRule, CutsIntervalsOnTimestamps) {
  EXPECT_THROW(IntervalClock(0), UsageError);
  EXPECT_THROW(IntervalClock(-1), UsageError);
  // 0.3 s intervals, frames every 0.1 s from t = 5: each third frame is its
  // interval's last, since the next one would fall in the next interval.
  IntervalClock clock(0.3);
  std::vector<std::size_t> closedAt;
  for (std::size_t frame = 0; frame < 10; ++frame) {
    const Close c = clock.add(5.0 + 0.1 * static_cast<double>(frame));
    if (c == Close::None) continue;
    EXPECT_EQ(c, Close::AtThisFrame);
    closedAt.push_back(frame);
    EXPECT_EQ(clock.closed().lastFrame, frame);
    EXPECT_EQ(clock.closed().firstFrame, frame - 2);
    EXPECT_EQ(clock.closed().index, frame / 3);
    EXPECT_NEAR(clock.closed().startTime, 5.0 + 0.1 * static_cast<double>(frame - 2), 1e-12);
    EXPECT_NEAR(clock.closed().endTime, 5.0 + 0.1 * static_cast<double>(frame), 1e-12);
  }
  EXPECT_EQ(closedAt, (std::vector<std::size_t>{2, 5, 8}));
  EXPECT_EQ(clock.frames(), 10u);
  EXPECT_EQ(clock.openFrames(), 1u);
  EXPECT_THROW(clock.add(5.0), UsageError);  // time goes backwards
}

TEST(IntervalRule, DroppedFramesDoNotShiftTheIntervals) {
  // 30 Hz, 0.5 s: without drops frames 14, 29, 44 close intervals 0, 1, 2.
  // Frame 14 dropped: frame 15 reveals that interval 0 had ended. Frame 28
  // dropped: 29 still closes its interval (the period is the shorter gap).
  IntervalClock clock(0.5);
  std::vector<std::pair<std::size_t, Close>> closes;
  std::vector<std::size_t> indexes;
  for (std::size_t frame = 0; frame < 50; ++frame) {
    if (frame == 14 || frame == 28) continue;
    const Close c = clock.add(static_cast<double>(frame) / 30.0);
    if (c == Close::None) continue;
    closes.emplace_back(frame, c);
    indexes.push_back(clock.closed().index);
  }
  const std::vector<std::pair<std::size_t, Close>> expected = {
      {15, Close::BeforeThisFrame}, {29, Close::AtThisFrame}, {44, Close::AtThisFrame}};
  EXPECT_EQ(closes, expected);
  EXPECT_EQ(indexes, (std::vector<std::size_t>{0, 1, 2}));
}

TEST(IntervalRule, AGapSkipsIntervalNumbers) {
  IntervalClock clock(0.5);
  EXPECT_EQ(clock.add(0.0), Close::None);
  EXPECT_EQ(clock.add(0.2), Close::None);
  EXPECT_EQ(clock.add(2.1), Close::BeforeThisFrame);  // intervals 1 to 3 have no frame
  EXPECT_EQ(clock.closed().index, 0u);
  EXPECT_EQ(clock.add(2.6), Close::BeforeThisFrame);  // 2.1 + 1.9 s stays in interval 4: not its last
  EXPECT_EQ(clock.closed().index, 4u);
}

TEST(IntervalRule, DecidesTheMostConfidentPairOfEachArm) {
  ConfidenceMap c;
  for (const std::string& n : allPairNames()) c[n] = 0.0;
  c["left_extended"] = 3.0;
  c["right_to_head"] = 1.5;
  IntervalDecision interval;
  interval.firstFrame = 10;
  interval.lastFrame = 12;
  const IntervalDecision d = decideInterval(interval, c);
  EXPECT_EQ(d.figure, fig(E, H));
  EXPECT_DOUBLE_EQ(d.leftConfidence, 1.0);  // 3 over 3 frames
  EXPECT_DOUBLE_EQ(d.rightConfidence, 0.5);
  EXPECT_EQ(d.firstFrame, 10u);
}

namespace {

// Ten pose pairs whose confidence grows by 1 per step when the State's
// "figure_left"/"figure_right" aspect names their pose, and 0 otherwise:
// they let a test drive the dance model with exact decisions.
void registerScriptedPairs(Core& core) {
  for (Arm arm : kArms) {
    for (Pose pose : kPoses) {
      const std::string aspect = std::string("figure_") + armName(arm);
      const int index = static_cast<int>(poseIndex(pose));
      PairOptions options;
      options.confidence = [aspect, index](const std::string&, const State& actual, const State&) {
        return actual.get<int>(aspect) == index ? 1.0 : 0.0;
      };
      core.registerPair(SimpleInverseModel::make(pairName(arm, pose), StringVector{aspect},
                                                 [](const State::KPtr&, const State::KPtr&) {
                                                   return Signals::KPtr(Signals::make());
                                                 }),
                        SimpleForwardModel::make("copy",
                                                 [aspect](const Signals::KPtr&) {
                                                   State::Ptr p = State::make();
                                                   p->put<int>(aspect, -1);
                                                   return State::KPtr(p);
                                                 }),
                        options);
    }
  }
}

State::KPtr figureState(const Figure& f, double time) {
  State::Ptr s = State::make();
  s->put<double>(kTimeAspect, time);
  s->put<int>("figure_left", static_cast<int>(poseIndex(f.left)));
  s->put<int>("figure_right", static_cast<int>(poseIndex(f.right)));
  return s;
}

}  // namespace

class DanceModelThreads : public ThreadsTest {};

HAMMER_INSTANTIATE_THREADS(DanceModelThreads);

TEST_P(DanceModelThreads, ReportsEachCompletePerformanceThroughTheHierarchy) {
  Core::Ptr core = makePoolCore();
  core->setConfidenceFunction([](const std::string&, const State&, const State&) { return 0.0; });
  registerScriptedPairs(*core);
  DanceOptions danceOptions;
  danceOptions.interval = 0.5;  // 5 frames at 10 Hz
  const DanceModel::Ptr model = DanceModel::registerWith(*core, danceOptions);
  EXPECT_EQ(core->levels(), 2u);

  std::promise<DanceDetection> first;
  std::size_t handled = 0;
  model->setHandler([&](const DanceDetection& d) {
    if (handled++ == 0) first.set_value(d);
  });
  std::future<DanceDetection> firstDetection = first.get_future();

  // Two performances with a partial one in between; each figure held 2
  // intervals of 5 frames at 10 Hz. The model decides on each interval's
  // last frame and resets the pose pairs itself; the test only reads.
  const Figures full = dance(2);
  const Figures partial(full.begin(), full.begin() + 10);
  const Figures script = concat({full, Figures(2, fig(R, R)), partial, full});
  std::size_t frame = 0;
  for (const Figure& f : script) {
    for (int k = 0; k < 5; ++k) {
      const double time = static_cast<double>(frame++) / 10.0;
      core->step(figureState(f, time));
      const ConfidenceMap confidences = core->confidences();
      if (frame % 5 == 0) {
        // An interval's last frame: the model decided, then its ChildReset
        // reset the ten pose pairs at the end of the step.
        for (const std::string& name : allPairNames()) EXPECT_EQ(confidences.at(name), 0.0) << name;
      }
      EXPECT_EQ(model->resets(), frame / 5);
    }
  }

  // Only the very first frame has no prediction to evaluate; every later
  // frame adds 1 to the pairs of its figure, so the decisions follow the
  // script exactly.
  EXPECT_EQ(model->decisionCount(), script.size());
  EXPECT_EQ(model->decisionsSince(script.size() - 1).size(), 1u);
  EXPECT_TRUE(model->decisionsSince(script.size()).empty());
  const std::vector<IntervalDecision> modelDecisions = model->decisions();
  ASSERT_EQ(modelDecisions.size(), script.size());
  for (std::size_t i = 0; i < script.size(); ++i) {
    EXPECT_EQ(modelDecisions[i].figure, script[i]) << i;
    EXPECT_EQ(modelDecisions[i].index, i);
    EXPECT_EQ(modelDecisions[i].firstFrame, 5 * i);
  }
  EXPECT_DOUBLE_EQ(modelDecisions[3].leftConfidence, 1.0);

  const std::vector<DanceDetection> detections = model->detections();
  ASSERT_EQ(detections.size(), 2u);
  EXPECT_EQ(model->detectionCount(), 2u);
  EXPECT_EQ(handled, 2u);
  const DanceDetection d1 = firstDetection.get();
  EXPECT_EQ(d1.number, 1u);
  EXPECT_EQ(d1.firstInterval, 2u);  // (resting, extended) held from interval 2
  EXPECT_EQ(d1.lastInterval, 16u);  // first interval of (to_hip, to_hip)
  EXPECT_EQ(d1.firstFrame, 10u);
  EXPECT_EQ(d1.lastFrame, 84u);
  EXPECT_NEAR(d1.startTime, 1.0, 1e-12);
  EXPECT_NEAR(d1.endTime, 8.4, 1e-12);
  EXPECT_GT(d1.confidence, 0.9);
  EXPECT_EQ(detections[1].number, 2u);
  EXPECT_EQ(detections[1].firstInterval, 18u + 2u + 10u + 2u);
  EXPECT_EQ(detections[1].lastInterval, 18u + 2u + 10u + 16u);
}
