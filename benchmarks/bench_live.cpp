// bench_live: the live pipeline of hammer-live with four people.
//
// - live/decision_latency/4_bodies: frames of four people, interleaved as a
//   30 Hz tracker sends them, routed one by one to their Macarena banks;
//   the latency from each frame's arrival to the JSON line of the decision
//   or detection it completes (counters p50_us, p99_us, max_us). Frames are
//   handed over as they arrive (no queue), as at 30 Hz a bank is idle
//   between two frames.
// - live/throughput/recording_4_bodies: a four-person CSV recording read
//   by RecordingSource and recognised to its end; items = frames, and
//   x_real_time = frames/s over the 120 frames/s of four people at 30 Hz.
// - live/throughput/udp_4_bodies: the same frames as datagrams on
//   127.0.0.1 through UdpSource (Block, so that none is dropped by the
//   queue; the kernel may drop some when the sender outruns the receiver:
//   counter received).
// - live/memory/simulated_hour_4_bodies: runSoak() (tools/common/soak.hpp)
//   over HAMMER_SOAK_MINUTES simulated minutes (default 60); counter
//   rss_growth_kib after the 5-minute warm-up.
// - live/arrangement/{core_per_body,pairs_in_one_core}: the two ways of
//   holding four people's pairs, measured on the same synthetic pairs (ten
//   constant-command pose pairs and one dependent pair per person, the
//   Macarena confidence function): four Cores stepped one by one with their
//   own person's State, or one Core of 44 pairs stepped once per tick with
//   a State holding every person's angles (which needs the tracker to
//   batch everyone's frames per tick), or that one Core stepped at each
//   person's frame as the frames arrive. Time per tick of four frames.
//
//   bench_live --benchmark_min_time=1

#include <benchmark/benchmark.h>

#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/udp.hpp>
#include <boost/make_shared.hpp>

#include <unistd.h>
#include <algorithm>
#include <array>
#include <cstdlib>
#include <fstream>
#include <ostream>
#include <string>
#include <thread>
#include <vector>

#include <hammer/hammer.hpp>
#include <hammer/live/events.hpp>
#include <hammer/live/router.hpp>
#include <hammer/live/source.hpp>
#include <hammer/skeleton/angles.hpp>
#include <hammer/skeleton/readers.hpp>
#include <hammer/skeleton/writer.hpp>

#include <hammer/macarena/confidence.hpp>
#include <hammer/macarena/nao/nao_models.hpp>
#include <hammer/macarena/runner.hpp>
#include "macarena_bank.hpp"
#include "null_stream.hpp"
#include "soak.hpp"

namespace HAMMER {
namespace bench {
namespace {

constexpr std::size_t kBodies = 4;

const std::vector<skeleton::Skeleton>& shippedFrames() {
  static const std::vector<skeleton::Skeleton> frames = [] {
    std::vector<skeleton::Skeleton> out;
    std::unique_ptr<skeleton::SkeletonReader> r = skeleton::openRecording(macarena::defaultRecordingPath());
    skeleton::Skeleton f;
    while (r->next(f)) out.push_back(f);
    return out;
  }();
  return frames;
}

// Frame of person k at tick t: the shipped recording, each person 200
// frames further into it.
skeleton::Skeleton personFrame(std::size_t k, std::uint64_t tick) {
  const std::vector<skeleton::Skeleton>& frames = shippedFrames();
  skeleton::Skeleton f = frames[(tick + 200 * k) % frames.size()];
  f.time = static_cast<double>(tick) / 30.0;
  f.body = static_cast<std::int64_t>(k);
  return f;
}

void BM_DecisionLatency(benchmark::State& state) {
  tools::NullBuffer nullBuffer;
  std::ostream nullStream(&nullBuffer);
  live::JsonLinesSink json(nullStream);
  live::LatencyRecorder latency;
  live::FanoutSink sink;
  sink.add(json);
  sink.add(latency);  // after the JSON line is written
  macarena::nao::NaoRobot nao;
  live::BodyRouter router(tools::macarenaBanks(nao, macarena::RecogniserOptions()), sink);
  live::Frame frame;
  std::uint64_t tick = 0;
  for (auto _ : state) {
    for (std::size_t k = 0; k < kBodies; ++k) {
      frame.skeleton = personFrame(k, tick);
      frame.arrival = live::Clock::now();
      router.push(frame);
    }
    ++tick;
  }
  state.SetItemsProcessed(static_cast<int64_t>(tick * kBodies));
  state.counters["events"] = static_cast<double>(latency.count());
  state.counters["p50_us"] = latency.percentile(0.5) * 1e6;
  state.counters["p99_us"] = latency.percentile(0.99) * 1e6;
  state.counters["max_us"] = latency.max() * 1e6;
}
BENCHMARK(BM_DecisionLatency)
    ->Name("live/decision_latency/4_bodies")
    ->Unit(benchmark::kMicrosecond)
    ->UseRealTime();

// A four-person recording (written once, in the temporary directory).
const std::string& fourPersonRecording() {
  static const std::string path = [] {
    const char* tmp = std::getenv("TMPDIR");
    std::string p =
        std::string(tmp != nullptr ? tmp : "/tmp") + "/bench_live_" + std::to_string(::getpid()) + ".csv";
    std::ofstream out(p);
    skeleton::CsvSkeletonWriter writer(out, skeleton::allJoints(), {},
                                       {"SYNTHETIC: four people replaying the shipped synthetic recording"},
                                       true);
    for (std::uint64_t tick = 0; tick < shippedFrames().size(); ++tick) {
      for (std::size_t k = 0; k < kBodies; ++k) writer.write(personFrame(k, tick));
    }
    return p;
  }();
  return path;
}

class Counter : public live::EventSink {
 public:
  void event(const live::Event&) override { ++events; }
  std::uint64_t events = 0;
};

void BM_RecordingThroughput(benchmark::State& state) {
  const std::string& path = fourPersonRecording();
  macarena::nao::NaoRobot nao;
  std::uint64_t frames = 0;
  for (auto _ : state) {
    live::RecordingSource source(path);
    Counter sink;
    live::BodyRouter router(tools::macarenaBanks(nao, macarena::RecogniserOptions()), sink);
    live::run(source, router, sink);
    frames += source.stats().frames;
    benchmark::DoNotOptimize(sink.events);
  }
  state.SetItemsProcessed(static_cast<int64_t>(frames));
  state.counters["x_real_time"] =
      benchmark::Counter(static_cast<double>(frames) / (30.0 * kBodies), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_RecordingThroughput)
    ->Name("live/throughput/recording_4_bodies")
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

void BM_UdpThroughput(benchmark::State& state) {
  std::vector<std::string> datagrams;
  {
    std::ifstream in(fourPersonRecording());
    std::string line;
    while (std::getline(in, line)) {
      if (!line.empty() && line[0] != '#') datagrams.push_back(line);
    }
  }
  macarena::nao::NaoRobot nao;
  std::uint64_t received = 0;
  std::uint64_t sent = 0;
  for (auto _ : state) {
    live::UdpOptions options;
    options.port = 0;
    options.idleTimeout = 0.2;
    options.queue.overflow = OverflowPolicy::Block;
    live::UdpSource source(options);
    Counter sink;
    live::BodyRouter router(tools::macarenaBanks(nao, macarena::RecogniserOptions()), sink);
    std::thread sender([&] {
      boost::asio::io_context io;
      boost::asio::ip::udp::socket socket(io, boost::asio::ip::udp::v4());
      const boost::asio::ip::udp::endpoint to(boost::asio::ip::make_address("127.0.0.1"), source.port());
      // At most kWindow datagrams in flight, so that the kernel's receive
      // buffer never overflows: the rate measured is the source's.
      constexpr std::uint64_t kWindow = 48;
      std::uint64_t n = 0;
      for (const std::string& d : datagrams) {
        while (n > kWindow && source.stats().frames + kWindow < n) std::this_thread::yield();
        socket.send_to(boost::asio::buffer(d), to);
        ++n;
      }
    });
    live::run(source, router, sink);
    sender.join();
    received += source.stats().frames;
    sent += datagrams.size() - 1;  // the header is not a frame
  }
  state.SetItemsProcessed(static_cast<int64_t>(received));
  state.counters["received"] = static_cast<double>(received) / static_cast<double>(sent);
}
BENCHMARK(BM_UdpThroughput)
    ->Name("live/throughput/udp_4_bodies")
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3)
    ->UseRealTime();

void BM_SimulatedHour(benchmark::State& state) {
  const char* minutes = std::getenv("HAMMER_SOAK_MINUTES");
  tools::SoakOptions options;
  options.minutes = minutes != nullptr ? std::atof(minutes) : 60.0;
  options.warmupMinutes = std::min(5.0, options.minutes / 2);
  tools::SoakResult r;
  for (auto _ : state) r = tools::runSoak(options);
  state.SetItemsProcessed(static_cast<int64_t>(r.frames));
  state.counters["simulated_minutes"] = options.minutes;
  state.counters["rss_warmup_kib"] = static_cast<double>(r.rssWarmupKiB);
  state.counters["rss_growth_kib"] = static_cast<double>(r.growthKiB());
  state.counters["bodies"] = static_cast<double>(r.bodies);
}
BENCHMARK(BM_SimulatedHour)
    ->Name("live/memory/simulated_hour_4_bodies")
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);

// ---------------------------------------------------------------- arrangement

// Ten constant-command pose pairs and one pair depending on them, for
// person @p k, on aspects "<k>/<arm angle>".
void registerPerson(Core& core, std::size_t k) {
  const std::string prefix = std::to_string(k) + "/";
  StringVector pairs;
  for (const macarena::Arm arm : macarena::kArms) {
    StringVector aspects;
    for (const std::string& a : macarena::armAspects(arm)) aspects.push_back(prefix + a);
    for (const macarena::Pose pose : macarena::kPoses) {
      const std::string name = prefix + macarena::pairName(arm, pose);
      const std::array<double, 3> goal = macarena::armAngles(macarena::referenceAngles(pose, pose), arm);
      Signals::Ptr command = Signals::make();
      State::Ptr prediction = State::make();
      for (std::size_t i = 0; i < 3; ++i) {
        command->put<double>(aspects[i], goal[i]);
        prediction->put<double>(aspects[i], goal[i]);
      }
      core.registerPair(SimpleInverseModel::make(name, aspects,
                                                 [command](const State::KPtr&, const State::KPtr&) {
                                                   return Signals::KPtr(command);
                                                 }),
                        SimpleForwardModel::make(name + "_forward", [prediction](const Signals::KPtr&) {
                          return State::KPtr(prediction);
                        }));
      pairs.push_back(name);
    }
  }
  const Signals::KPtr empty = Signals::make();
  PairOptions options;
  options.confidence = [](const std::string&, const State&, const State&) { return 0.0; };
  core.registerPair(SimpleInverseModel::make(prefix + "dance", StringVector(), pairs,
                                             [empty](const State::KPtr&, const State::KPtr&,
                                                     const ConfidenceMap&) { return Signals::KPtr(empty); }),
                    SimpleForwardModel::make(prefix + "dance_forward",
                                             [](const Signals::KPtr&) { return State::KPtr(State::make()); }),
                    options);
}

void putPerson(State& state, std::size_t k, std::uint64_t tick) {
  const skeleton::ArmAngles a = skeleton::computeArmAngles(personFrame(k, tick));
  const std::string prefix = std::to_string(k) + "/";
  const double values[6] = {a.leftArmShoulder,  a.leftArmHip,  a.leftElbow,
                            a.rightArmShoulder, a.rightArmHip, a.rightElbow};
  for (std::size_t i = 0; i < 6; ++i) state.put<double>(prefix + skeleton::armAngleAspects()[i], values[i]);
}

CoreOptions singleThread() {
  CoreOptions o;
  o.threads = 1;
  return o;
}

void BM_CorePerBody(benchmark::State& state) {
  std::vector<Core::Ptr> cores;
  std::vector<std::vector<State::Ptr>> states(kBodies);
  for (std::size_t k = 0; k < kBodies; ++k) {
    cores.push_back(Core::make(singleThread()));
    cores[k]->setConfidenceFunction(macarena::makeMacarenaConfidence());
    registerPerson(*cores[k], k);
  }
  // States prepared up front, so that only the steps are timed.
  const std::uint64_t ticks = 300;
  for (std::size_t k = 0; k < kBodies; ++k) {
    for (std::uint64_t t = 0; t < ticks; ++t) {
      State::Ptr s = State::make();
      putPerson(*s, k, t);
      states[k].push_back(s);
    }
  }
  std::uint64_t tick = 0;
  for (auto _ : state) {
    for (std::size_t k = 0; k < kBodies; ++k) cores[k]->step(states[k][tick % ticks]);
    ++tick;
  }
  state.SetItemsProcessed(static_cast<int64_t>(tick * kBodies));
  state.counters["pairs"] = static_cast<double>(kBodies * cores[0]->pairCount());
}
BENCHMARK(BM_CorePerBody)->Name("live/arrangement/core_per_body")->Unit(benchmark::kMicrosecond);

// One Core of every person's pairs, stepped @p stepsPerTick times per tick:
// once when the tracker batches everyone's frames into one State, or once
// per person when frames arrive one by one (the whole Core runs for one
// person's new angles).
void BM_PairsInOneCore(benchmark::State& state, std::size_t stepsPerTick) {
  Core::Ptr core = Core::make(singleThread());
  core->setConfidenceFunction(macarena::makeMacarenaConfidence());
  for (std::size_t k = 0; k < kBodies; ++k) registerPerson(*core, k);
  const std::uint64_t ticks = 300;
  std::vector<State::Ptr> states;
  for (std::uint64_t t = 0; t < ticks; ++t) {
    State::Ptr s = State::make();
    for (std::size_t k = 0; k < kBodies; ++k) putPerson(*s, k, t);
    states.push_back(s);
  }
  std::uint64_t tick = 0;
  for (auto _ : state) {
    for (std::size_t k = 0; k < stepsPerTick; ++k) core->step(states[tick % ticks]);
    ++tick;
  }
  state.SetItemsProcessed(static_cast<int64_t>(tick * kBodies));
  state.counters["pairs"] = static_cast<double>(core->pairCount());
}
BENCHMARK_CAPTURE(BM_PairsInOneCore, batched, std::size_t(1))
    ->Name("live/arrangement/pairs_in_one_core")
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_PairsInOneCore, per_frame, kBodies)
    ->Name("live/arrangement/pairs_in_one_core_per_frame")
    ->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace bench
}  // namespace HAMMER

BENCHMARK_MAIN();
