#include "soak.hpp"

#include "resident_memory.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ostream>
#include <thread>
#include <vector>

#include <hammer/live/events.hpp>
#include <hammer/live/router.hpp>
#include <hammer/live/source.hpp>
#include <hammer/skeleton/readers.hpp>

#include <hammer/macarena/nao/nao_models.hpp>
#include <hammer/macarena/runner.hpp>
#include "macarena_bank.hpp"
#include "null_stream.hpp"
#include "program.hpp"

namespace HAMMER {
namespace tools {

SoakResult runSoak(const SoakOptions& o) {
  if (!(o.minutes > 0) || o.bodies == 0 || !(o.stay > 0) || o.gap < 0 || o.warmupMinutes < 0 ||
      o.warmupMinutes >= o.minutes) {
    throw UsageError("soak: minutes > 0, bodies >= 1, stay > 0, gap >= 0 and 0 <= warm-up < minutes");
  }
  std::vector<skeleton::Skeleton> frames;
  {
    const std::string path = o.recording.empty() ? macarena::defaultRecordingPath() : o.recording;
    std::unique_ptr<skeleton::SkeletonReader> reader = skeleton::openRecording(path);
    skeleton::Skeleton f;
    while (reader->next(f)) frames.push_back(f);
    if (frames.empty()) throw UsageError("soak: " + path + " holds no frame");
  }

  NullBuffer nullBuffer;
  std::ostream nullStream(&nullBuffer);
  live::JsonLinesSink json(nullStream);
  live::LatencyRecorder latency;
  // hammer-live's counter (program.hpp): an anticipation, a gesture seen
  // coming, is neither a decision nor a detection.
  EventCounter counter;
  live::FanoutSink sink;
  sink.add(json);
  sink.add(latency);
  sink.add(counter);
  macarena::nao::NaoRobot nao;
  live::RouterOptions routerOptions;
  routerOptions.maxBodies = o.bodies;
  live::BankFactory banks = macarenaBanks(nao, macarena::RecogniserOptions());
  if (o.extraBanks) banks = live::combineBanks({banks, o.extraBanks});
  live::BodyRouter router(banks, sink, routerOptions);
  live::SourceOptions sourceOptions;
  sourceOptions.overflow = OverflowPolicy::Block;
  sourceOptions.capacity = 256;
  live::PushSource source("soak", sourceOptions);
  source.setErrorHandler([&sink](const ParseError& e) { sink.malformed(e); });

  const double period = 1.0 / 30.0;
  const std::uint64_t steps = static_cast<std::uint64_t>(o.minutes * 60.0 * 30.0);
  const std::uint64_t warmupSteps = static_cast<std::uint64_t>(o.warmupMinutes * 60.0 * 30.0);
  const double cycle = o.stay + o.gap;
  // The producer: at each 30 Hz tick, a frame of every person present.
  std::thread producer([&] {
    skeleton::Skeleton f;
    for (std::uint64_t step = 0; step < steps; ++step) {
      const double t = static_cast<double>(step) * period;
      for (std::size_t slot = 0; slot < o.bodies; ++slot) {
        // Slots are staggered so that people leave at different times.
        const double local = t + static_cast<double>(slot) * cycle / static_cast<double>(o.bodies);
        const double phase = std::fmod(local, cycle);
        if (phase >= o.stay) continue;  // this slot's person has left
        const std::uint64_t visit = static_cast<std::uint64_t>(local / cycle);
        const std::size_t frame =
            static_cast<std::size_t>(phase / period + 0.5 + 97.0 * static_cast<double>(visit)) %
            frames.size();
        f = frames[frame];
        f.time = t;
        f.body = static_cast<std::int64_t>(visit * o.bodies + slot);
        source.push(f);
      }
    }
    source.finish();
  });

  SoakResult r;
  r.rssStartKiB = tools::residentKiB();
  const std::uint64_t sampleEvery = std::uint64_t{30} * 60;  // one simulated minute
  const auto t0 = std::chrono::steady_clock::now();
  std::uint64_t lastStep = 0;
  live::Frame frame;
  while (source.next(frame)) {
    router.push(frame);
    ++r.frames;
    const std::uint64_t step = static_cast<std::uint64_t>(std::llround(frame.skeleton.time / period));
    if (step != lastStep && step % sampleEvery == 0) {
      const std::size_t rss = tools::residentKiB();
      if (r.rssWarmupKiB == 0 && step >= warmupSteps) r.rssWarmupKiB = rss;
      if (step > warmupSteps) r.rssMaxAfterWarmupKiB = std::max(r.rssMaxAfterWarmupKiB, rss);
    }
    lastStep = step;
  }
  producer.join();
  router.finish();
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.rssEndKiB = tools::residentKiB();
  if (r.rssWarmupKiB == 0) r.rssWarmupKiB = r.rssEndKiB;
  r.rssMaxAfterWarmupKiB = std::max(r.rssMaxAfterWarmupKiB, r.rssEndKiB);
  const live::RouterStats stats = router.stats();
  r.bodies = stats.created;
  r.retired = stats.retired;
  r.decisions = counter.decisions();
  r.detections = counter.detections();
  r.latencyP50 = latency.percentile(0.5);
  r.latencyP99 = latency.percentile(0.99);
  return r;
}

}  // namespace tools
}  // namespace HAMMER
