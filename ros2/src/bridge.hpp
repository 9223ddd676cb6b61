#pragma once

/** @file
 * The ROS 2 bridge: one more live source and one more event sink.
 *
 *      /body_tracking_data (MarkerArray) ─┐                  ┌─> /hammer/events (Event)
 *      or /hammer/skeleton (Skeleton) ────┼─> Bridge::source()  Bridge::sink() ─┼─> /hammer/confidences
 *      /humans/bodies/tracked (IdsList) ──┘   (live::PushSource)  (live::EventSink)  └─> ros_discovery_info
 *      /hammer/control (String) ──> BridgeOptions::control (live teaching's commands)
 *                                                                                      (+ the Nao trajectory,
 *                                                                                       recognition.hpp)
 *                                                  │                    ^
 *                                                  v                    │
 *                                           live::BodyRouter ── banks ──┘
 *
 * A thread of the bridge waits on the DDS readers, converts each message
 * (markers.hpp) and pushes one frame per body into source(); the caller
 * runs the router on it (live::run) with sink() among its sinks, so the
 * recognisers are the live ones, not a second runtime. Input that cannot be
 * used is reported through the source (a ParseError naming the topic, the
 * message number and what was wrong), and the bridge goes on.
 *
 * The body list (hri_msgs/IdsList, ROS4HRI) gates bodies: once a list has
 * arrived, only the bodies it names are passed on, and a body whose frames
 * were passed on and that a new list no longer names is retired at once
 * (live::PushSource::retire(), in order behind its frames already queued:
 * the router retires it with RetireReason::Requested, without waiting for
 * its absence time); a body that reappears gets a new bank.
 *
 * With BridgeOptions::group, the bridge is a member of that group
 * (group.hpp): it passes on the frames of the bodies it owns only (the
 * others are skipped as the message is read: a MarkerArray is read
 * straight from its serialized form, and another member's bodies cost
 * only the walk over their markers), retires
 * (label `requested`) a body that moves to another member, and publishes a
 * `notice` on the events topic each time the members it counts change.
 *
 * Thread safety: start() from one thread, stop() from any; source() is read by
 * one consumer (the router); sink() is called by the router's thread;
 * trajectoryWriter() may publish from any thread.
 */

#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <string>
#include <thread>

#include <hammer/live/events.hpp>
#include <hammer/live/source.hpp>

#include "dds.hpp"
#include "discovery_info.hpp"
#include "group.hpp"
#include "markers.hpp"
#include "messages.hpp"
#include "tf_bodies.hpp"

namespace HAMMER {
namespace ros2 {

/** Which message the bridge reads skeletons from. */
enum class InputKind {
  Markers,   ///< visualization_msgs/MarkerArray (Azure Kinect ROS driver)
  Skeleton,  ///< hammer_msgs/Skeleton
  Tf         ///< tf2_msgs/TFMessage with ROS4HRI's per-body joint frames (tf_bodies.hpp)
};

/** Settings of a Bridge; the defaults are what hammer-ros2 --help lists. */
struct BridgeOptions {
  DomainOptions domain;
  InputKind input = InputKind::Markers;
  std::string markersTopic = "/body_tracking_data";
  std::string skeletonTopic = "/hammer/skeleton";
  std::string tfTopic = "/tf";
  /**
   * With the tf input: the fixed joints of the body model, which
   * robot_state_publisher sends once on /tf_static (tf2's static QoS:
   * reliable, transient local, keep last 100). Empty: not read.
   */
  std::string tfStaticTopic = "/tf_static";
  std::string bodiesTopic = "/humans/bodies/tracked";
  std::string eventsTopic = "/hammer/events";
  std::string confidencesTopic = "/hammer/confidences";
  /** Empty: no trajectory writer. */
  std::string trajectoryTopic = "/hammer/joint_trajectory";
  /**
   * QoS of the skeleton input: reliable like the Azure Kinect driver's
   * publisher. The depth is the reader's own history (it plays no part in
   * matching): 100 messages let the bridge ride out a stall of its thread
   * without losing frames.
   */
  QosProfile inputQos = QosProfile::rosDefault(100);
  /**
   * Per-body outputs, ROS4HRI's way: PREFIX/<id>/events and
   * PREFIX/<id>/confidences beside the aggregate topics (BodyTopics).
   * Empty: none.
   */
  std::string perBodyPrefix = "/humans/bodies";
  /** QoS of every output and of the body list. */
  QosProfile outputQos = QosProfile::rosDefault(10);
  std::string nodeName = "hammer_ros2";
  std::string nodeNamespace = "/";
  /** Bridges with the same group share the bodies (group.hpp); empty: this bridge alone. */
  std::string group;
  /** The group's lease (seconds): how soon a dead member's bodies move. */
  double lease = 1.0;
  /** The Gid layout of ros_discovery_info (the robot's ROS 2 release). */
  DiscoveryLayout discovery = DiscoveryLayout::Humble;
  /** Queue between the DDS thread and the router (live::PushSource). */
  live::SourceOptions queue;
  /**
   * A std_msgs/String topic of control commands (live teaching: each line
   * of a message's data is one command, handed to BridgeOptions::control
   * on the bridge's DDS thread). Empty, or no handler: not subscribed.
   */
  std::string controlTopic;
  std::function<void(const std::string& line)> control;

  /** The ROS topic of the input that BridgeOptions::input selects. */
  const std::string& inputTopic() const {
    return input == InputKind::Markers    ? markersTopic
           : input == InputKind::Skeleton ? skeletonTopic
                                          : tfTopic;
  }
};

/**
 * The per-body topics of ROS4HRI (REP-155): each body's events and
 * confidences on PREFIX/<id>/events and PREFIX/<id>/confidences, the same
 * messages as on the aggregate topics. A body's writers are made at its
 * first output and listed in ros_discovery_info; a body whose id is not a
 * valid ROS name token (letters, digits and '_', not starting with a
 * digit; e.g. an Azure Kinect body "3") has none.
 *
 * Thread safety: the router's thread only (the event sink and the banks).
 */
class BodyTopics {
 public:
  /** @p participant and @p discovery must outlive it. */
  BodyTopics(Participant& participant, const std::string& prefix, const QosProfile& qos,
             DiscoveryInfo& discovery);
  /** The body's events writer; null if it has none. @throws DdsError */
  EventWriter* events(const std::string& body);
  /** The body's confidences writer; null if it has none. @throws DdsError */
  ConfidencesWriter* confidences(const std::string& body);

 private:
  struct Writers {
    std::unique_ptr<EventWriter> events;
    std::unique_ptr<ConfidencesWriter> confidences;
  };
  Writers* writersOf(const std::string& body);

  Participant& participant_;
  std::string prefix_;
  QosProfile qos_;
  DiscoveryInfo& discovery_;
  std::map<std::string, Writers> writers_;
};

/**
 * Publishes what the router tells on /hammer/events: decisions and
 * detections, bodies entering and retired, input that was rejected, and
 * notices (a frame a bank could not use, the body cap reached).
 */
class DdsEventSink : public live::EventSink {
 public:
  /** @p events and @p ids must outlive the sink; so must @p perBody, if not null. */
  DdsEventSink(EventWriter& events, BodyIds& ids);
  /** Publishes each body's events on its own topic too. */
  void setBodyTopics(BodyTopics* perBody) { perBody_ = perBody; }
  void event(const live::Event& event) override;
  void bodyEntered(std::int64_t body, double time) override;
  void bodyRetired(std::int64_t body, double lastSeen, double now, live::RetireReason reason) override;
  void notice(const std::string& message) override;
  void malformed(const ParseError& error) override;

  /** Decisions (or detections) published so far; any thread. */
  std::uint64_t published(live::EventKind kind) const;

 private:
  void publish(const EventRecord& r);

  EventWriter& events_;
  BodyIds& ids_;
  BodyTopics* perBody_ = nullptr;
  std::atomic<std::uint64_t> decisions_{0};
  std::atomic<std::uint64_t> detections_{0};
  std::atomic<std::uint64_t> anticipations_{0};
  std::atomic<std::uint64_t> executions_{0};
};

/** The bridge (see the file comment). */
class Bridge {
 public:
  /**
   * Joins the domain and creates every reader and writer, then publishes
   * the node's entities on ros_discovery_info.
   * @throws DdsError, UsageError (bad topic name)
   */
  explicit Bridge(const BridgeOptions& options);
  /** stop() */
  ~Bridge();
  Bridge(const Bridge&) = delete;
  Bridge& operator=(const Bridge&) = delete;

  /** Starts the thread that reads the DDS topics into source(). */
  void start();
  /** Stops that thread and finishes source() (its queued frames are still handed out). Idempotent. */
  void stop();

  /**
   * Waits until every matched reader has acknowledged everything written
   * (so that the last events of a run are not lost when the process exits).
   * @return false if some reader had not after @p timeout
   */
  bool flush(std::chrono::milliseconds timeout);

  live::SkeletonSource& source() { return source_; }
  live::EventSink& sink() { return sink_; }
  /** The confidences writer; null if BridgeOptions::confidencesTopic is empty. */
  ConfidencesWriter* confidencesWriter() { return confidences_.get(); }
  /** The trajectory writer; null if BridgeOptions::trajectoryTopic is empty. */
  TrajectoryWriter* trajectoryWriter() { return trajectory_.get(); }
  BodyIds& bodyIds() { return ids_; }
  /** The per-body topics; null if BridgeOptions::perBodyPrefix is empty. */
  BodyTopics* bodyTopics() { return bodyTopics_.get(); }
  const BridgeOptions& options() const { return options_; }
  /** The node's participant, for the readers and writers of other parts (execution.hpp). */
  Participant& participant() { return participant_; }
  /** The node's entities on ros_discovery_info (add to it, then publish() again). */
  DiscoveryInfo& discovery() { return *discovery_; }
  /** The participant's GUID (as ros_discovery_info lists it). */
  Guid guid() const { return participant_.guid(); }

  /** Decisions (or detections) published so far. */
  std::uint64_t published(live::EventKind kind) const { return sink_.published(kind); }
  /** Messages read so far on the skeleton input. */
  std::uint64_t messages() const { return messages_.load(); }

 private:
  void readLoop();
  void takeInput();
  void takeBodies();
  void takeControl();
  bool wanted(const std::string& body, Group::Clock::time_point now);
  void pass(std::vector<BodyFrame>& frames, live::Clock::time_point arrival);
  void rebalance();

  BridgeOptions options_;
  Participant participant_;
  BodyIds ids_;
  live::PushSource source_;
  std::unique_ptr<EventWriter> events_;
  std::unique_ptr<ConfidencesWriter> confidences_;
  std::unique_ptr<TrajectoryWriter> trajectory_;
  std::unique_ptr<DiscoveryInfo> discovery_;
  std::unique_ptr<BodyTopics> bodyTopics_;
  std::unique_ptr<Group> group_;
  bool groupSettled_ = false;  // DDS thread only
  DdsEventSink sink_;
  std::string inputTopic_;  // DDS name, for messages
  dds_entity_t inputReader_ = 0;
  dds_entity_t bodiesReader_ = 0;
  dds_entity_t tfStaticReader_ = 0;
  dds_entity_t controlReader_ = 0;
  Entity waitset_;
  dds_entity_t stopCondition_ = 0;
  std::mutex stopMutex_;
  std::thread thread_;
  std::atomic<std::uint64_t> messages_{0};
  // Read and written by the DDS thread only.
  bool haveBodyList_ = false;
  std::set<std::string> trackedBodies_;
  std::set<std::string> gatedBodies_;   // bodies whose frames were held back, for one notice each
  std::set<std::string> passedBodies_;  // bodies whose frames were passed on since last listed
  std::uint64_t bodyLists_ = 0;
  TfBodies tfBodies_;
};

}  // namespace ros2
}  // namespace HAMMER
