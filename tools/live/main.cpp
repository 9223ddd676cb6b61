// hammer-live: the Macarena recogniser on a live skeleton stream, one model
// bank per tracked person (docs/live.md).
//
//   hammer-live SOURCE [--events FILE|-] [options]
//   hammer-live --udp HOST:PORT [--events FILE|-] [options]
//
// SOURCE is a recording in any format the skeleton library reads, a FIFO,
// or '-' for stdin; with --udp, datagrams of the project's CSV format (one
// row each) are received instead. Decisions and detections are printed as
// text and, with --events, written as JSON lines (to stdout with '-'; the
// text then goes to stderr).
//
// Expected output on the shipped recording (shortened):
//
//   hammer-live: Nao Macarena recogniser on .../macarena_synthetic.csv, decision every 0.500 s
//   body 0 entered at 0.00 s
//   body 0  decision 0  0.00-0.47 s  (resting, resting)  confidence 0.97
//   ...
//   body 0  >>> macarena #1 detected  1.00-10.97 s  confidence 0.93
//   ...
//   hammer-live: 1446 frames, 1 bodies, 96 decisions, 3 detections; latency p50 ... ms, p99 ... ms
//
// Exit status: 0 when the source ended normally (or was interrupted), 1 if
// it failed, 2 on a usage error.

#include <pthread.h>
#include <signal.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <memory>
#include <string>
#include <thread>

#include <hammer/errors.hpp>
#include <hammer/live/events.hpp>
#include <hammer/live/router.hpp>
#include <hammer/live/source.hpp>

#include "macarena/nao/nao_models.hpp"
#include "macarena_bank.hpp"

namespace {

using namespace HAMMER;

const char* const kUsage =
    "usage: hammer-live SOURCE [--events FILE|-] [options]\n"
    "       hammer-live --udp HOST:PORT [--events FILE|-] [options]\n"
    "  SOURCE              a skeleton recording (own CSV, MSRC-12, PRECOG), a FIFO, or - for stdin;\n"
    "                      a CSV 'body' column gives each row's person (0 without it)\n"
    "  --udp HOST:PORT     receive one CSV row per datagram on HOST:PORT (HOST defaults to 127.0.0.1;\n"
    "                      port 0 picks a free one); a datagram starting with a column name is a header\n"
    "  --events FILE|-     write every decision and detection as a JSON line to FILE (- = stdout,\n"
    "                      and the text then goes to stderr)\n"
    "  --interval SECONDS  frame time per decision (default 0.5: the paper's 15 frames at 30 Hz)\n"
    "  --absence SECONDS   retire a person after this much frame time without a frame (default 2)\n"
    "  --max-bodies N      people tracked at once; a new one retires the longest absent (default 8)\n"
    "  --queue N           frames queued between the reader and the recogniser (default 1024)\n"
    "  --overflow POLICY   keep-latest (drop the oldest queued frame; default for --udp) or block\n"
    "                      (lossless, default for SOURCE: a pipe then waits for HAMMER)\n"
    "  --idle SECONDS      with --udp: stop this long after the last datagram (default: never)\n"
    "  --quiet             print detections, people entering and leaving, and the summary only\n"
    "  --help              print this help and exit\n"
    "exit status: 0 when the source ended or was interrupted, 1 if it failed, 2 on a usage error\n";

struct Arguments {
  std::string source;
  bool udp = false;
  live::UdpOptions udpOptions;
  std::string events;
  double interval = 0.5;
  live::RouterOptions router;
  std::size_t queue = 1024;
  std::string overflow;
  double idle = 0;
  bool quiet = false;
  bool help = false;
};

double parseSeconds(const std::string& option, const std::string& text) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || *end != '\0' || !(v > 0) || v > 1e6) {
    throw UsageError(option + " expects a positive number of seconds, not \"" + text + "\"");
  }
  return v;
}

std::size_t parseCount(const std::string& option, const std::string& text) {
  char* end = nullptr;
  const unsigned long long v = std::strtoull(text.c_str(), &end, 10);
  if (text.empty() || text[0] == '-' || *end != '\0' || v < 1 || v > 1000000) {
    throw UsageError(option + " expects a whole number from 1 to 1000000, not \"" + text + "\"");
  }
  return static_cast<std::size_t>(v);
}

Arguments parse(int argc, char** argv) {
  Arguments a;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    const auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw UsageError(arg + " expects a value");
      return argv[++i];
    };
    if (arg == "--help" || arg == "-h") {
      a.help = true;
      return a;
    } else if (arg == "--udp") {
      a.udp = true;
      live::parseUdpEndpoint(value(), a.udpOptions);
    } else if (arg == "--events") {
      a.events = value();
    } else if (arg == "--interval") {
      a.interval = parseSeconds(arg, value());
    } else if (arg == "--absence") {
      a.router.absence = parseSeconds(arg, value());
    } else if (arg == "--max-bodies") {
      a.router.maxBodies = parseCount(arg, value());
    } else if (arg == "--queue") {
      a.queue = parseCount(arg, value());
    } else if (arg == "--overflow") {
      a.overflow = value();
      if (a.overflow != "block" && a.overflow != "keep-latest") {
        throw UsageError("--overflow expects block or keep-latest, not \"" + a.overflow + "\"");
      }
    } else if (arg == "--idle") {
      a.idle = parseSeconds(arg, value());
    } else if (arg == "--quiet") {
      a.quiet = true;
    } else if (arg != "-" && !arg.empty() && arg[0] == '-') {
      throw UsageError("unknown option " + arg);
    } else if (a.source.empty()) {
      a.source = arg;
    } else {
      throw UsageError("more than one source given: " + arg);
    }
  }
  if (a.udp == !a.source.empty()) throw UsageError("give either a SOURCE (a path or -) or --udp HOST:PORT");
  if (a.events == "-" && a.source == "-") {
    // Allowed: the events go to stdout, the frames come from stdin.
  }
  return a;
}

std::string milliseconds(double seconds) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.3f ms", seconds * 1e3);
  return buffer;
}

/** Counts the events (for the summary) and passes nothing on. */
class Counter : public live::EventSink {
 public:
  void event(const live::Event& e) override {
    ++(e.kind == live::EventKind::Decision ? decisions : detections);
  }
  std::uint64_t decisions = 0;
  std::uint64_t detections = 0;
};

int run(const Arguments& args) {
  // SIGINT and SIGTERM end the source, so that the summary is printed; they
  // are blocked here, before any thread starts, and waited for by one thread.
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGINT);
  sigaddset(&signals, SIGTERM);
  sigaddset(&signals, SIGUSR1);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);

  std::ostream& text = args.events == "-" ? std::cerr : std::cout;
  std::unique_ptr<std::ofstream> eventsFile;
  std::ostream* events = nullptr;
  if (args.events == "-") {
    events = &std::cout;
  } else if (!args.events.empty()) {
    eventsFile.reset(new std::ofstream(args.events, std::ios::out | std::ios::trunc));
    if (!eventsFile->is_open()) throw Error("cannot open " + args.events + " for writing");
    events = eventsFile.get();
  }

  std::unique_ptr<live::SkeletonSource> source;
  live::SourceOptions queue;
  queue.capacity = args.queue;
  if (args.udp) {
    live::UdpOptions udp = args.udpOptions;
    udp.queue = queue;
    if (args.overflow == "block") udp.queue.overflow = OverflowPolicy::Block;
    udp.idleTimeout = args.idle;
    source.reset(new live::UdpSource(udp));
  } else {
    queue.overflow = args.overflow == "keep-latest" ? OverflowPolicy::KeepLatest : OverflowPolicy::Block;
    source.reset(new live::RecordingSource(args.source, queue));
  }

  macarena::nao::NaoRobot robot;
  macarena::RecogniserOptions recogniser;
  recogniser.interval = args.interval;
  live::TextSink textSink(text, !args.quiet);
  std::unique_ptr<live::JsonLinesSink> jsonSink;
  live::LatencyRecorder latency;
  Counter counter;
  live::FanoutSink sink;
  if (events != nullptr) {
    jsonSink.reset(new live::JsonLinesSink(*events));
    sink.add(*jsonSink);
  }
  sink.add(textSink);
  // Last, so that the latency includes writing the JSON line and the text.
  sink.add(latency);
  sink.add(counter);
  live::BodyRouter router(live::macarenaBanks(robot, recogniser), sink, args.router);

  char every[32];
  std::snprintf(every, sizeof every, "%.3f s", args.interval);
  text << "hammer-live: " << robot.name() << " Macarena recogniser on " << source->name()
       << ", decision every " << every << " of frame time\n";
  if (args.udp) text << "listening on " << source->name() << "\n";
  text.flush();

  live::SkeletonSource* watched = source.get();
  std::thread waiter([&signals, watched] {
    int signal = 0;
    sigwait(&signals, &signal);
    if (signal != SIGUSR1) watched->close();
  });
  int status = 0;
  try {
    live::run(*source, router, sink);
  } catch (const std::exception& e) {
    router.finish();
    text << "hammer-live: " << source->name() << ": " << e.what() << "\n";
    status = 1;
  }
  pthread_kill(waiter.native_handle(), SIGUSR1);
  waiter.join();

  const live::SourceStats s = source->stats();
  const live::RouterStats r = router.stats();
  text << "hammer-live: " << s.frames << " frames, " << r.created << " bodies, " << counter.decisions
       << " decisions, " << counter.detections << " detections";
  if (s.dropped != 0) text << ", " << s.dropped << " frames dropped (queue full)";
  if (s.malformed != 0) text << ", " << s.malformed << " malformed lines skipped";
  if (r.outOfOrder != 0) text << ", " << r.outOfOrder << " frames out of order";
  if (r.failed != 0) text << ", " << r.failed << " frames not usable";
  if (latency.count() != 0) {
    text << "; latency from frame arrival to event p50 " << milliseconds(latency.percentile(0.5)) << ", p99 "
         << milliseconds(latency.percentile(0.99)) << ", max " << milliseconds(latency.max());
  }
  text << "\n";
  text.flush();
  return status;
}

}  // namespace

int main(int argc, char** argv) {
  Arguments args;
  try {
    args = parse(argc, argv);
  } catch (const UsageError& e) {
    std::cerr << "hammer-live: " << e.what() << "\n" << kUsage;
    return 2;
  }
  if (args.help) {
    std::cout << kUsage;
    return 0;
  }
  try {
    return run(args);
  } catch (const std::exception& e) {
    std::cerr << "hammer-live: " << e.what() << "\n";
    return 1;
  }
}
