// hammer-ros2: HAMMER as a ROS 2 node, on Cyclone DDS, without ROS 2
// installed (docs/ros2.md). It reads body tracking from a ROS 2 topic, runs
// the live Macarena recogniser per body (the same banks as hammer-live),
// and publishes decisions, detections, confidences and the Nao's imitation.
//
//   hammer-ros2 [--domain N] [--input markers|skeleton] [--events-topic T] [options]
//
// Expected output beside a tracker that publishes /body_tracking_data:
//
//   hammer-ros2: node /hammer_ros2 on DDS domain 0, reading visualization_msgs/MarkerArray from
//   /body_tracking_data body 1 entered at 1.00 s body 1  decision 0  1.00-1.47 s  (resting, resting)
//   confidence 0.97
//   ...
//   hammer-ros2: 1446 messages, 1446 frames, 1 bodies, 96 decisions, 3 detections; latency ...
//
// Exit status: 0 after SIGINT or SIGTERM, 1 if the bridge failed, 2 on a usage error.

#include <pthread.h>
#include <signal.h>

#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <memory>
#include <string>
#include <thread>

#include <hammer/errors.hpp>
#include <hammer/live/events.hpp>
#include <hammer/live/router.hpp>

#include "bridge.hpp"
#include "macarena/nao/nao_models.hpp"
#include "recognition.hpp"

namespace {

using namespace HAMMER;

const char* const kUsage =
    "usage: hammer-ros2 [--domain N] [--input markers|skeleton] [--events-topic TOPIC] [options]\n"
    "\n"
    "HAMMER's Macarena recogniser as a ROS 2 node (/hammer_ros2), one model bank per tracked body.\n"
    "ROS 2 needs not be installed: the node speaks DDS (Cyclone DDS) with ROS 2's names and types.\n"
    "\n"
    "Inputs (subscriptions):\n"
    "  /body_tracking_data      visualization_msgs/msg/MarkerArray   with --input markers (default): the\n"
    "                           Azure Kinect ROS driver's markers, one per joint, id = body * 100 + joint\n"
    "                           (k4abt joint index), metres, depth camera frame\n"
    "  /hammer/skeleton         hammer_msgs/msg/Skeleton             with --input skeleton\n"
    "  /humans/bodies/tracked   hri_msgs/msg/IdsList                 ROS4HRI body list: once one arrived,\n"
    "                           only the bodies it lists are recognised\n"
    "Outputs (publications):\n"
    "  /hammer/events           hammer_msgs/msg/Event                decision, detection, entered,\n"
    "                           retired, rejected (input that could not be used) and notice\n"
    "  /hammer/confidences      hammer_msgs/msg/Confidences          every pair's confidence, per frame\n"
    "  /hammer/joint_trajectory trajectory_msgs/msg/JointTrajectory  the Nao imitating each decision\n"
    "  ros_discovery_info       rmw_dds_common/msg/ParticipantEntitiesInfo (so ros2 node list shows it)\n"
    "QoS: reliable, volatile, keep last 10 (ROS 2's default profile), the skeleton input keep last 100\n"
    "(a best-effort publisher needs --input-qos best-effort); ros_discovery_info reliable, transient\n"
    "local, keep last 1.\n"
    "\n"
    "Options:\n"
    "  --domain N               DDS domain = ROS_DOMAIN_ID of the robot (default: $ROS_DOMAIN_ID, else 0)\n"
    "  --input markers|skeleton which input to read (default markers)\n"
    "  --markers-topic TOPIC    default /body_tracking_data\n"
    "  --skeleton-topic TOPIC   default /hammer/skeleton\n"
    "  --bodies-topic TOPIC     default /humans/bodies/tracked; 'none': no body list\n"
    "  --events-topic TOPIC     default /hammer/events\n"
    "  --confidences-topic T    default /hammer/confidences; 'none': not published\n"
    "  --trajectory-topic T     default /hammer/joint_trajectory; 'none': not published\n"
    "  --input-qos reliable|best-effort   reliability of the skeleton input (default reliable)\n"
    "  --depth N                keep-last depth of the outputs and the body list (default 10)\n"
    "  --input-depth N          keep-last depth of the skeleton input (default 100)\n"
    "  --loopback               talk on 127.0.0.1 only, unicast discovery (tests, one machine);\n"
    "                           otherwise Cyclone DDS's configuration applies ($CYCLONEDDS_URI)\n"
    "  --interval SECONDS       frame time per decision (default 0.5)\n"
    "  --absence SECONDS        retire a body after this much frame time without a frame (default 2)\n"
    "  --max-bodies N           bodies tracked at once (default 8)\n"
    "  --quiet                  print detections, bodies and the summary only\n"
    "  --help                   print this help and exit\n"
    "exit status: 0 after SIGINT or SIGTERM, 1 if the bridge failed, 2 on a usage error\n";

struct Arguments {
  ros2::BridgeOptions bridge;
  double interval = 0.5;
  live::RouterOptions router;
  bool quiet = false;
  bool help = false;
};

unsigned long parseNumber(const std::string& option, const std::string& text, unsigned long low,
                          unsigned long high) {
  char* end = nullptr;
  const unsigned long long v = std::strtoull(text.c_str(), &end, 10);
  if (text.empty() || text[0] == '-' || *end != '\0' || v < low || v > high) {
    throw UsageError(option + " expects a whole number from " + std::to_string(low) + " to " +
                     std::to_string(high) + ", not \"" + text + "\"");
  }
  return static_cast<unsigned long>(v);
}

double parseSeconds(const std::string& option, const std::string& text) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || *end != '\0' || !(v > 0) || v > 1e6) {
    throw UsageError(option + " expects a positive number of seconds, not \"" + text + "\"");
  }
  return v;
}

std::string topicOrNone(const std::string& option, const std::string& text) {
  if (text == "none") return "";
  ros2::ddsTopicName(text);  // validates
  (void)option;
  return text;
}

Arguments parse(int argc, char** argv) {
  Arguments a;
  if (const char* env = std::getenv("ROS_DOMAIN_ID")) {
    if (*env != '\0') a.bridge.domain.domain = parseNumber("ROS_DOMAIN_ID", env, 0, 232);
  }
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    const auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw UsageError(arg + " expects a value");
      return argv[++i];
    };
    if (arg == "--help" || arg == "-h") {
      a.help = true;
      return a;
    } else if (arg == "--domain") {
      a.bridge.domain.domain = parseNumber(arg, value(), 0, 232);
    } else if (arg == "--input") {
      const std::string v = value();
      if (v == "markers") {
        a.bridge.input = ros2::InputKind::Markers;
      } else if (v == "skeleton") {
        a.bridge.input = ros2::InputKind::Skeleton;
      } else {
        throw UsageError("--input expects markers or skeleton, not \"" + v + "\"");
      }
    } else if (arg == "--markers-topic") {
      a.bridge.markersTopic = topicOrNone(arg, value());
    } else if (arg == "--skeleton-topic") {
      a.bridge.skeletonTopic = topicOrNone(arg, value());
    } else if (arg == "--bodies-topic") {
      a.bridge.bodiesTopic = topicOrNone(arg, value());
    } else if (arg == "--events-topic") {
      a.bridge.eventsTopic = topicOrNone(arg, value());
    } else if (arg == "--confidences-topic") {
      a.bridge.confidencesTopic = topicOrNone(arg, value());
    } else if (arg == "--trajectory-topic") {
      a.bridge.trajectoryTopic = topicOrNone(arg, value());
    } else if (arg == "--input-qos") {
      const std::string v = value();
      if (v != "reliable" && v != "best-effort") {
        throw UsageError("--input-qos expects reliable or best-effort, not \"" + v + "\"");
      }
      a.bridge.inputQos.reliable = v == "reliable";
    } else if (arg == "--depth") {
      a.bridge.outputQos.depth = static_cast<std::uint32_t>(parseNumber(arg, value(), 1, 100000));
    } else if (arg == "--input-depth") {
      a.bridge.inputQos.depth = static_cast<std::uint32_t>(parseNumber(arg, value(), 1, 100000));
    } else if (arg == "--loopback") {
      a.bridge.domain.loopback = true;
    } else if (arg == "--interval") {
      a.interval = parseSeconds(arg, value());
    } else if (arg == "--absence") {
      a.router.absence = parseSeconds(arg, value());
    } else if (arg == "--max-bodies") {
      a.router.maxBodies = parseNumber(arg, value(), 1, 1000);
    } else if (arg == "--quiet") {
      a.quiet = true;
    } else {
      throw UsageError("unknown argument " + arg);
    }
  }
  if (a.bridge.eventsTopic.empty()) throw UsageError("--events-topic cannot be none");
  const std::string& input =
      a.bridge.input == ros2::InputKind::Markers ? a.bridge.markersTopic : a.bridge.skeletonTopic;
  if (input.empty()) throw UsageError("the input topic cannot be none");
  return a;
}

int run(const Arguments& args) {
  // SIGINT and SIGTERM stop the bridge: blocked here, before Cyclone DDS
  // starts its threads, and waited for by one thread of ours.
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGINT);
  sigaddset(&signals, SIGTERM);
  sigaddset(&signals, SIGUSR1);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);

  std::ostream& text = std::cout;
  ros2::Bridge bridge(args.bridge);
  macarena::nao::NaoRobot robot;
  macarena::RecogniserOptions recogniser;
  recogniser.interval = args.interval;

  live::TextSink textSink(text, !args.quiet);
  live::LatencyRecorder latency;
  std::unique_ptr<ros2::ImitationSink> imitation;
  if (bridge.trajectoryWriter() != nullptr)
    imitation.reset(new ros2::ImitationSink(*bridge.trajectoryWriter(), args.interval));
  live::FanoutSink sink;
  sink.add(bridge.sink());
  // The latency is measured once the event is on the wire, before the rest.
  sink.add(latency);
  if (imitation) sink.add(*imitation);
  sink.add(textSink);
  live::BodyRouter router(ros2::rosBanks(robot, recogniser, bridge.confidencesWriter(), bridge.bodyIds()),
                          sink, args.router);

  const std::string input = args.bridge.input == ros2::InputKind::Markers
                                ? "visualization_msgs/MarkerArray from " + args.bridge.markersTopic
                                : "hammer_msgs/Skeleton from " + args.bridge.skeletonTopic;
  text << "hammer-ros2: node " << args.bridge.nodeNamespace << args.bridge.nodeName << " on DDS domain "
       << args.bridge.domain.domain << (args.bridge.domain.loopback ? " (127.0.0.1 only)" : "")
       << ", reading " << input << ", events on " << args.bridge.eventsTopic << "\n";
  text.flush();

  std::thread waiter([&signals, &bridge] {
    int signal = 0;
    sigwait(&signals, &signal);
    if (signal != SIGUSR1) bridge.stop();
  });
  bridge.start();
  int status = 0;
  try {
    live::run(bridge.source(), router, sink);
  } catch (const std::exception& e) {
    router.finish();
    text << "hammer-ros2: " << e.what() << "\n";
    status = 1;
  }
  pthread_kill(waiter.native_handle(), SIGUSR1);
  waiter.join();
  bridge.stop();
  // The last events (the bodies retired at the end) reach the subscribers
  // before the participant goes.
  if (!bridge.flush(std::chrono::milliseconds(2000))) {
    text << "hammer-ros2: some subscribers did not acknowledge the last messages\n";
  }

  const live::SourceStats s = bridge.source().stats();
  const live::RouterStats r = router.stats();
  text << "hammer-ros2: " << bridge.messages() << " messages, " << s.frames << " frames, " << r.created
       << " bodies, " << bridge.published(live::EventKind::Decision) << " decisions, "
       << bridge.published(live::EventKind::Detection) << " detections";
  if (s.dropped != 0) text << ", " << s.dropped << " frames dropped (queue full)";
  if (s.malformed != 0) text << ", " << s.malformed << " problems reported";
  if (r.failed != 0) text << ", " << r.failed << " frames not usable";
  if (latency.count() != 0) {
    char figures[96];
    std::snprintf(figures, sizeof figures, "; latency from message arrival to event p50 %.3f ms, p99 %.3f ms",
                  latency.percentile(0.5) * 1e3, latency.percentile(0.99) * 1e3);
    text << figures;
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
    std::cerr << "hammer-ros2: " << e.what() << "\n" << kUsage;
    return 2;
  }
  if (args.help) {
    std::cout << kUsage;
    return 0;
  }
  try {
    return run(args);
  } catch (const std::exception& e) {
    std::cerr << "hammer-ros2: " << e.what() << "\n";
    return 1;
  }
}
