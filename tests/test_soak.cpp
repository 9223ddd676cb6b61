// The live soak (tools/common/soak.hpp) counts events as hammer-live's
// closing summary does (tools/common/program.hpp, EventCounter): a gesture
// seen coming (an anticipation) is neither a decision nor a detection; a
// detection of any bank is one.

#include <gtest/gtest.h>

#include <cstdint>
#include <memory>

#include <hammer/live/events.hpp>
#include <hammer/live/router.hpp>

#include "soak.hpp"

using namespace HAMMER;

namespace {

// Beside each person's Macarena bank: an anticipation every frame and a
// detection every 50th frame of its body, counted as they are emitted.
struct Emitted {
  std::uint64_t anticipations = 0;
  std::uint64_t detections = 0;
};

class Announcer : public live::BodyBank {
 public:
  Announcer(std::int64_t body, Emitted& emitted) : body_(body), emitted_(emitted) {}
  void frame(const live::Frame& frame, live::EventSink& sink) override {
    live::Event e;
    e.body = body_;
    e.time = frame.skeleton.time;
    e.arrival = frame.arrival;
    e.label = "wave";
    e.kind = live::EventKind::Anticipation;
    sink.event(e);
    ++emitted_.anticipations;
    if (++frames_ % 50 != 0) return;
    e.kind = live::EventKind::Detection;
    sink.event(e);
    ++emitted_.detections;
  }

 private:
  std::int64_t body_;
  Emitted& emitted_;
  std::uint64_t frames_ = 0;
};

tools::SoakOptions shortSoak() {
  tools::SoakOptions o;
  o.minutes = 1;
  o.warmupMinutes = 0.5;
  o.bodies = 2;
  o.stay = 20;
  o.gap = 5;
  return o;
}

TEST(Soak, CountsDetectionsButNotAnticipations) {
  const tools::SoakResult macarena = tools::runSoak(shortSoak());
  ASSERT_GT(macarena.decisions, 0u);

  Emitted emitted;
  tools::SoakOptions o = shortSoak();
  o.extraBanks = [&emitted](std::int64_t body) { return std::make_unique<Announcer>(body, emitted); };
  const tools::SoakResult both = tools::runSoak(o);
  ASSERT_GT(emitted.anticipations, 0u);
  ASSERT_GT(emitted.detections, 0u);
  EXPECT_EQ(both.frames, macarena.frames);
  EXPECT_EQ(emitted.anticipations, both.frames);
  // The Macarena banks' events are the same in both runs; the extra banks
  // add their detections and nothing for their anticipations.
  EXPECT_EQ(both.decisions, macarena.decisions);
  EXPECT_EQ(both.detections, macarena.detections + emitted.detections);
}

}  // namespace
