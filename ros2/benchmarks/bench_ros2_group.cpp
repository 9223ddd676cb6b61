// Bridges of a group as a robot team would run them: hammer-ros2 processes
// on 127.0.0.1 (a private domain per scenario), fed by a Fast DDS peer that
// plays the Azure Kinect driver at 30 Hz in real time (MarkerArrays of every
// body, each the shipped recording), its events read back by the peer.
//
//   BM_Failover          three bridges in a group at the default lease
//                        (1 s); the one owning most bodies is killed
//                        (SIGKILL) mid-stream; the time from the kill to the
//                        peer receiving each of its bodies' `entered` from
//                        the member that takes it over. Target: two leases
//                        and one frame (2,033 ms).
//   BM_ThreeBridgesAgainstOne
//                        per-body decision latency of three bridges in a
//                        group against one bridge alone, 12 bodies: four
//                        pairs of scenarios interleaved in one run (1, 3,
//                        3, 1, 1, 3, 3, 1), the ratio of each pair's
//                        percentiles (target: p50 within 10 %), their
//                        median, smallest and largest, and the load average
//                        before each scenario.
//   BM_DecisionLatency   per-body decision latency: from the peer writing
//                        the frame that completes a decision interval to the
//                        peer receiving that body's decision, for BRIDGES
//                        bridges (1: no group; 3: one group) and BODIES
//                        bodies in all: the bodies one bridge (and three)
//                        keep at p99 <= 10 ms.
//
// Counters p50_ms, p99_ms, max_ms: percentiles over every sample of the run
// (a body's decision, or a body's failover); samples; expected (decisions
// the frames complete); cpu_ms_per_s: CPU time (user + system, every
// thread) of the busiest bridge per second of frames, and of all bridges
// (cpu_ms_per_s_all); most_bodies: the bodies the busiest bridge owns.
// Iteration time: the p50 (manual time).
//
//   nice build/bench_ros2_group                       (about 8 minutes)
//   nice build/bench_ros2_group --benchmark_filter=Failover
//   nice build/bench_ros2_group --benchmark_filter=AgainstOne
//
// HAMMER_BENCH_BRIDGE=PATH runs another hammer-ros2 than the build's (two
// builds compared on one machine). Every process is started and stopped
// here (BridgeProcess); each scenario
// gets a domain of its own (HAMMER_ROS2_DOMAIN, default 170, plus its
// number), so a killed bridge's leftovers never meet the next scenario.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include <benchmark/benchmark.h>

#include "bridge_process.hpp"
#include "fastdds_peer.hpp"
#include "group.hpp"
#include "group_logs.hpp"
#include "peer_events.hpp"
#include "replay.hpp"

#include "Event_PubSubTypes.h"
#include "MarkerArray_PubSubTypes.h"

namespace {

using namespace std::chrono_literals;
using namespace HAMMER;
namespace peer = ros2::peer;
using Clock = std::chrono::steady_clock;
using EventMsg = hammer_msgs::msg::dds_::Event_;
using MarkerArray = visualization_msgs::msg::dds_::MarkerArray_;

constexpr double kFrameRate = 30.0;
constexpr auto kFramePeriod = std::chrono::microseconds(33333);
constexpr auto kTimeout = 30s;
constexpr std::size_t kFramesPerInterval = 15;
// Timed decision intervals per latency scenario, after two of warm-up.
constexpr std::size_t kIntervals = 40;
constexpr std::size_t kWarmupFrames = 2 * kFramesPerInterval;
constexpr double kDefaultLease = 1.0;  // hammer-ros2's default --lease
const char* const kGroup = "bench";

unsigned scenarioDomain() {
  static unsigned next = 0;
  unsigned base = 170;
  if (const char* env = std::getenv("HAMMER_ROS2_DOMAIN"))
    base = static_cast<unsigned>(std::strtoul(env, nullptr, 10));
  return std::min(base, 212u) + (next++ % 20);
}

std::string bridgeProgram() {
  const char* other = std::getenv("HAMMER_BENCH_BRIDGE");
  return other != nullptr && *other != '\0' ? other : HAMMER_ROS2_BRIDGE;
}

struct Percentiles {
  double p50 = 0, p99 = 0, max = 0;
  std::size_t samples = 0;
};

Percentiles percentiles(std::vector<double> values) {
  Percentiles p;
  if (values.empty()) return p;
  std::sort(values.begin(), values.end());
  // Nearest rank: the smallest value with at least q of the samples at or below it.
  const auto at = [&](double q) {
    const auto rank = static_cast<std::size_t>(std::ceil(q * static_cast<double>(values.size())));
    return values[std::max<std::size_t>(rank, 1) - 1];
  };
  p.p50 = at(0.5);
  p.p99 = at(0.99);
  p.max = values.back();
  p.samples = values.size();
  return p;
}

/**
 * The bridges of one scenario and the peer that feeds them: the peer's
 * participant, its reader of /hammer/events and its writer of
 * /body_tracking_data on the scenario's domain.
 */
class Fleet {
 public:
  /** Starts @p bridges bridges (nodes /bench_a, /bench_b, ...), in one group if more than one. */
  Fleet(int bridges, int maxBodies)
      : domain_(scenarioDomain()),
        participant_(domain_),
        events_(participant_, "rt/hammer/events", {true, false, 0}),
        markers_(participant_, "rt/body_tracking_data", {true, false, 0}),
        grouped_(bridges > 1) {
    for (int i = 0; i < bridges; ++i) {
      const std::string name = std::string("bench_") + static_cast<char>('a' + i);
      // --depth: the events writer keeps every decision of a burst (one per body) until the peer has it.
      std::vector<std::string> args = {"--loopback", "--domain",     std::to_string(domain_),
                                       "--quiet",    "--max-bodies", std::to_string(maxBodies),
                                       "--depth",    "1000"};
      if (grouped_) args.insert(args.end(), {"--group", kGroup});
      args.insert(args.end(), {"--ros-args", "-r", "__node:=" + name});
      bridges_[name].reset(
          new peer::BridgeProcess(bridgeProgram(), args, "/tmp/hammer_bench_ros2_group_" + name + ".log"));
      live_.insert(name);
    }
  }

  /**
   * Waits until every bridge has matched the peer, counts every member of
   * its group, and has reported a probe (both sides of the input matched:
   * nothing sent after it is lost). False on a timeout.
   */
  bool ready() {
    if (!markers_.waitForMatch(kTimeout, static_cast<int>(live_.size()))) return false;
    if (grouped_) {
      const bool settled = peer::retryUntil(
          kTimeout, [] {},
          [&] {
            for (const std::string& n : live_) {
              if (peer::settledMembers(bridges_[n]->log(), kGroup) != static_cast<int>(live_.size()))
                return false;
            }
            return true;
          });
      if (!settled) return false;
      for (const std::string& n : live_) members_[n] = peer::memberIn(bridges_[n]->log());
    }
    return drain();
  }

  /**
   * Sends a probe (a marker of no joint) until every live bridge has
   * reported it: each handles its input in order, so it has then handled
   * every frame sent before. False on a timeout.
   */
  bool drain() {
    MarkerArray probe;
    visualization_msgs::msg::dds_::Marker_ m;
    m.id_(99 * 100 + 95 - static_cast<int>(probes_ % 4));
    const std::string text = "joint index " + std::to_string(95 - static_cast<int>(probes_ % 4)) + " ";
    ++probes_;
    const std::size_t from = events_.snapshot().size();
    probe.markers_().push_back(m);
    return peer::retryUntil(
        kTimeout, [&] { markers_.write(probe); },
        [&] {
          const auto seen = events_.snapshot();
          const auto by = events_.sources();
          std::set<std::string> reported;
          for (std::size_t k = from; k < seen.size() && k < by.size(); ++k) {
            if (seen[k].kind_() == "rejected" && seen[k].label_().find(text) != std::string::npos)
              reported.insert(peer::prefixOf(by[k]));
          }
          return reported.size() >= live_.size();
        });
  }

  /**
   * Sends frames @p first .. @p first + @p count - 1 of @p bodies bodies
   * (ids 1..bodies), one MarkerArray every 1/30 s, remembering when each
   * went out; @p before(n) runs before frame n.
   */
  template <typename Before>
  void stream(std::size_t first, std::size_t count, int bodies, Before&& before) {
    if (sent_.size() < first + count) sent_.resize(first + count);
    std::vector<skeleton::Skeleton> frame(static_cast<std::size_t>(bodies));
    auto next = Clock::now();
    for (std::size_t n = first; n < first + count; ++n) {
      if (!before(n)) return;
      for (int b = 1; b <= bodies; ++b) frame[static_cast<std::size_t>(b - 1)] = ros2::bench::frameAt(n, b);
      MarkerArray array = peer::markersOf(frame, frame[0].time);
      next += kFramePeriod;
      std::this_thread::sleep_until(next);
      sent_[n] = Clock::now();
      markers_.write(array);
    }
  }

  /**
   * Per-body decision latencies (seconds) of the frames from @p firstFrame
   * on: from the frame a decision is stamped with (the last of its
   * interval, which closes it) going out to the decision arriving.
   */
  std::vector<double> decisionLatencies(std::size_t firstFrame, std::size_t& decisions) {
    const auto all = events_.snapshot();
    const auto arrived = events_.arrivals();
    std::vector<double> out;
    decisions = 0;
    for (std::size_t i = 0; i < all.size() && i < arrived.size(); ++i) {
      if (all[i].kind_() != "decision") continue;
      const auto n = static_cast<std::size_t>(std::llround(peer::seconds(all[i]) * kFrameRate));
      if (n < firstFrame || n >= sent_.size()) continue;
      ++decisions;
      out.push_back(std::chrono::duration<double>(arrived[i] - sent_[n]).count());
    }
    return out;
  }

  /** The member owning @p body among the live bridges (rendezvous hashing, as they do). */
  std::string ownerOf(int body) const {
    std::set<std::string> members;
    for (const std::string& n : live_) members.insert(members_.at(n));
    const std::string owner = ros2::rendezvousOwner(members, std::to_string(body));
    for (const auto& m : members_) {
      if (m.second == owner) return m.first;
    }
    return "";
  }

  /** SIGKILLs bridge @p name; returns when it is dead. */
  Clock::time_point kill(const std::string& name) {
    bridges_[name]->kill();
    live_.erase(name);
    return Clock::now();
  }

  /** The time of the first `entered` of @p body that arrived after @p since, if any. */
  bool enteredAfter(int body, Clock::time_point since, Clock::time_point& at) {
    const auto all = events_.snapshot();
    const auto arrived = events_.arrivals();
    const std::string id = std::to_string(body);
    for (std::size_t i = 0; i < all.size() && i < arrived.size(); ++i) {
      if (arrived[i] > since && all[i].kind_() == "entered" && all[i].body_id_() == id) {
        at = arrived[i];
        return true;
      }
    }
    return false;
  }

  /** CPU seconds each live bridge has used so far. */
  std::vector<double> cpu() const {
    std::vector<double> out;
    for (const std::string& n : live_) out.push_back(bridges_.at(n)->cpuSeconds());
    return out;
  }

  /** The most bodies of 1..@p bodies that one live bridge owns. */
  int mostBodies(int bodies) const {
    if (!grouped_) return bodies;
    std::map<std::string, int> owned;
    for (int b = 1; b <= bodies; ++b) ++owned[ownerOf(b)];
    int most = 0;
    for (const auto& o : owned) most = std::max(most, o.second);
    return most;
  }

  /** What the bridges wrote (for an error message). */
  std::string logs() const {
    std::string out;
    for (const auto& b : bridges_) out += "--- " + b.first + "\n" + b.second->log().substr(0, 2000);
    return out;
  }

 private:
  unsigned domain_;
  peer::Participant participant_;
  peer::Reader<EventMsg, hammer_msgs::msg::dds_::Event_PubSubType> events_;
  peer::Writer<MarkerArray, visualization_msgs::msg::dds_::MarkerArray_PubSubType> markers_;
  bool grouped_;
  // Destroyed before the peer's entities: every bridge is stopped first.
  std::map<std::string, std::unique_ptr<peer::BridgeProcess>> bridges_;
  std::set<std::string> live_;
  std::map<std::string, std::string> members_;  // bridge name → member id
  std::vector<Clock::time_point> sent_;
  std::size_t probes_ = 0;
};

void setCounters(benchmark::State& state, const Percentiles& p) {
  state.counters["p50_ms"] = p.p50 * 1e3;
  state.counters["p99_ms"] = p.p99 * 1e3;
  state.counters["max_ms"] = p.max * 1e3;
  state.counters["samples"] = static_cast<double>(p.samples);
}

void BM_Failover(benchmark::State& state) {
  constexpr int kBodies = 12;
  std::vector<double> failovers;
  for (auto _ : state) {
    Fleet fleet(3, kBodies);
    if (!fleet.ready()) {
      state.SkipWithError(("the bridges did not start: " + fleet.logs()).c_str());
      return;
    }
    std::map<std::string, std::vector<int>> owned;
    for (int b = 1; b <= kBodies; ++b) owned[fleet.ownerOf(b)].push_back(b);
    std::string victim = owned.begin()->first;
    for (const auto& o : owned) {
      if (o.second.size() > owned[victim].size()) victim = o.first;
    }
    // Two seconds of frames, the kill between two frames, then frames until
    // every body of the victim has entered elsewhere (at most 5 s).
    const std::size_t killAt = 60, limit = 150;
    Clock::time_point killed;
    std::vector<double> thisKill;
    fleet.stream(0, killAt + limit, kBodies, [&](std::size_t n) {
      if (n == killAt) killed = fleet.kill(victim);
      if (n <= killAt) return true;
      thisKill.clear();
      for (int b : owned[victim]) {
        Clock::time_point at;
        if (!fleet.enteredAfter(b, killed, at)) return true;
        thisKill.push_back(std::chrono::duration<double>(at - killed).count());
      }
      return false;
    });
    if (thisKill.size() != owned[victim].size()) {
      state.SkipWithError(("a body of the killed bridge did not enter elsewhere: " + fleet.logs()).c_str());
      return;
    }
    const auto span = std::minmax_element(thisKill.begin(), thisKill.end());
    std::fprintf(stderr, "kill of /%s (%zu bodies): failover %.0f to %.0f ms\n", victim.c_str(),
                 thisKill.size(), *span.first * 1e3, *span.second * 1e3);
    state.SetIterationTime(*span.second);
    failovers.insert(failovers.end(), thisKill.begin(), thisKill.end());
  }
  setCounters(state, percentiles(failovers));
  state.counters["lease_ms"] = kDefaultLease * 1e3;
  state.counters["target_ms"] = (2 * kDefaultLease + 1 / kFrameRate) * 1e3;
}
BENCHMARK(BM_Failover)->UseManualTime()->Iterations(5)->Unit(benchmark::kMillisecond);

/** One latency scenario: what the peer measured and what the bridges used. */
struct LatencyRun {
  Percentiles latency;
  std::size_t decisions = 0;
  double cpuMax = 0;  // CPU seconds per second of frames, the busiest bridge
  double cpuAll = 0;  // the same, all bridges
  int mostBodies = 0;
  std::string error;  // empty if the scenario ran
};

/** @p bridges bridges (a group if more than one), @p bodies bodies, kIntervals timed intervals. */
LatencyRun latencyRun(int bridges, int bodies) {
  LatencyRun run;
  Fleet fleet(bridges, bodies);
  if (!fleet.ready()) {
    run.error = "the bridges did not start: " + fleet.logs();
    return run;
  }
  run.mostBodies = fleet.mostBodies(bodies);
  const std::vector<double> cpuBefore = fleet.cpu();
  const auto began = Clock::now();
  const std::size_t frames = kWarmupFrames + kIntervals * kFramesPerInterval;
  fleet.stream(0, frames, bodies, [](std::size_t) { return true; });
  if (!fleet.drain()) {
    run.error = "the bridges did not report the last probe: " + fleet.logs();
    return run;
  }
  const std::vector<double> cpuAfter = fleet.cpu();
  const double seconds = std::chrono::duration<double>(Clock::now() - began).count();
  for (std::size_t i = 0; i < cpuAfter.size() && i < cpuBefore.size(); ++i) {
    const double used = (cpuAfter[i] - cpuBefore[i]) / seconds;
    run.cpuMax = std::max(run.cpuMax, used);
    run.cpuAll += used;
  }
  run.latency = percentiles(fleet.decisionLatencies(kWarmupFrames, run.decisions));
  return run;
}

void setCounters(benchmark::State& state, const LatencyRun& run, int bodies) {
  setCounters(state, run.latency);
  state.counters["expected"] = static_cast<double>(kIntervals * static_cast<std::size_t>(bodies));
  state.counters["cpu_ms_per_s"] = run.cpuMax * 1e3;
  state.counters["cpu_ms_per_s_all"] = run.cpuAll * 1e3;
  state.counters["most_bodies"] = run.mostBodies;
}

double loadAverage() {
  double load[1] = {0};
  return getloadavg(load, 1) == 1 ? load[0] : -1;
}

void BM_DecisionLatency(benchmark::State& state) {
  const int bridges = static_cast<int>(state.range(0)), bodies = static_cast<int>(state.range(1));
  LatencyRun run;
  for (auto _ : state) {
    run = latencyRun(bridges, bodies);
    if (!run.error.empty()) {
      state.SkipWithError(run.error.c_str());
      return;
    }
    state.SetIterationTime(run.latency.p50);
  }
  setCounters(state, run, bodies);
  state.counters["bodies_per_bridge"] = static_cast<double>(bodies) / bridges;
}
// The bodies one bridge keeps, then what three bridges keep.
BENCHMARK(BM_DecisionLatency)
    ->ArgNames({"bridges", "bodies"})
    ->Args({1, 4})
    ->Args({1, 12})
    ->Args({1, 24})
    ->Args({1, 36})
    ->Args({1, 48})
    ->Args({3, 12})
    ->Args({3, 36})
    ->Args({3, 72})
    ->Args({3, 108})
    ->UseManualTime()
    ->Iterations(1)
    ->Unit(benchmark::kMillisecond);

struct Spread {
  double median = 0, min = 0, max = 0;
};

Spread spread(std::vector<double> values) {
  Spread s;
  if (values.empty()) return s;
  std::sort(values.begin(), values.end());
  const std::size_t n = values.size();
  s.median = n % 2 == 1 ? values[n / 2] : (values[n / 2 - 1] + values[n / 2]) / 2;
  s.min = values.front();
  s.max = values.back();
  return s;
}

void BM_ThreeBridgesAgainstOne(benchmark::State& state) {
  const int bodies = static_cast<int>(state.range(0));
  constexpr int kPairs = 4;
  std::vector<double> p50, p99, cpu, threeP50;
  for (auto _ : state) {
    for (int pair = 0; pair < kPairs; ++pair) {
      // 1, 3, then 3, 1: a drift of the machine's load over the run weighs on both sides alike.
      const int order[2] = {pair % 2 == 0 ? 1 : 3, pair % 2 == 0 ? 3 : 1};
      LatencyRun runs[2];
      double loads[2] = {0, 0};
      for (int k = 0; k < 2; ++k) {
        loads[k] = loadAverage();
        runs[k] = latencyRun(order[k], bodies);
        if (!runs[k].error.empty()) {
          state.SkipWithError(runs[k].error.c_str());
          return;
        }
      }
      const LatencyRun& one = order[0] == 1 ? runs[0] : runs[1];
      const LatencyRun& three = order[0] == 1 ? runs[1] : runs[0];
      p50.push_back(three.latency.p50 / one.latency.p50);
      threeP50.push_back(three.latency.p50);
      p99.push_back(three.latency.p99 / one.latency.p99);
      cpu.push_back(three.cpuMax / one.cpuMax);
      for (int k = 0; k < 2; ++k) {
        const LatencyRun& r = runs[k];
        std::fprintf(stderr,
                     "pair %d, %d bridge%s (load %.1f): p50 %.2f ms, p99 %.2f ms, %zu of %zu decisions, "
                     "busiest bridge %d bodies, %.0f ms CPU/s (all %.0f)\n",
                     pair + 1, order[k], order[k] == 1 ? "" : "s", loads[k], r.latency.p50 * 1e3,
                     r.latency.p99 * 1e3, r.decisions, kIntervals * static_cast<std::size_t>(bodies),
                     r.mostBodies, r.cpuMax * 1e3, r.cpuAll * 1e3);
      }
      std::fprintf(stderr, "pair %d: 3 bridges / 1 bridge: p50 %.2f, p99 %.2f, busiest CPU %.2f\n", pair + 1,
                   p50.back(), p99.back(), cpu.back());
    }
    state.SetIterationTime(threeP50.empty() ? 0 : spread(threeP50).median);
  }
  const auto put = [&](const char* name, const std::vector<double>& values) {
    const Spread s = spread(values);
    state.counters[std::string(name) + "_median"] = s.median;
    state.counters[std::string(name) + "_min"] = s.min;
    state.counters[std::string(name) + "_max"] = s.max;
  };
  put("p50_3_vs_1", p50);
  put("p99_3_vs_1", p99);
  put("cpu_3_vs_1", cpu);
  state.counters["target"] = 1.10;
}
BENCHMARK(BM_ThreeBridgesAgainstOne)
    ->ArgNames({"bodies"})
    ->Arg(12)
    ->UseManualTime()
    ->Iterations(1)
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
