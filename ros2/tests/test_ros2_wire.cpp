// Cyclone DDS (the bridge's side) and Fast DDS (the peer) in one process,
// on 127.0.0.1 only: the wire between them, without the recogniser. Each
// message type the bridge writes is read back field by field by Fast DDS,
// and a MarkerArray written by Fast DDS is read by the bridge's reader.

#include <chrono>
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "bridge_process.hpp"
#include "dds.hpp"
#include "discovery_info.hpp"
#include "fastdds_peer.hpp"
#include "markers.hpp"
#include "messages.hpp"

#include "Confidences_PubSubTypes.h"
#include "Event_PubSubTypes.h"
#include "JointTrajectory_PubSubTypes.h"
#include "MarkerArray_PubSubTypes.h"
#include "ParticipantEntitiesInfo_PubSubTypes.h"

namespace {

using namespace std::chrono_literals;
namespace peer = HAMMER::ros2::peer;
namespace msg = hammer_msgs::msg::dds_;

constexpr auto kTimeout = 15s;

TEST(Ros2Wire, CycloneWritesFastDdsReads) {
  const unsigned domain = peer::privateDomain(0);
  HAMMER::ros2::DomainOptions options;
  options.domain = domain;
  options.loopback = true;
  HAMMER::ros2::Participant cyclone(options, "enclave=/;");
  HAMMER::ros2::EventWriter events(cyclone, "/hammer/events", HAMMER::ros2::QosProfile::rosDefault());
  HAMMER::ros2::ConfidencesWriter confidences(cyclone, "/hammer/confidences",
                                              HAMMER::ros2::QosProfile::rosDefault());
  HAMMER::ros2::TrajectoryWriter trajectory(cyclone, "/nao/trajectory",
                                            HAMMER::ros2::QosProfile::rosDefault());
  HAMMER::ros2::DiscoveryInfo info(cyclone, "/", "hammer_ros2");
  info.addWriter(events.handle());
  info.publish();

  peer::Participant fast(domain);
  peer::Reader<msg::Event_, msg::Event_PubSubType> eventReader(fast, "rt/hammer/events", {true, false, 100});
  peer::Reader<msg::Confidences_, msg::Confidences_PubSubType> confidenceReader(fast, "rt/hammer/confidences",
                                                                                {true, false, 100});
  peer::Reader<trajectory_msgs::msg::dds_::JointTrajectory_,
               trajectory_msgs::msg::dds_::JointTrajectory_PubSubType>
      trajectoryReader(fast, "rt/nao/trajectory", {true, false, 100});
  peer::Reader<rmw_dds_common::msg::dds_::ParticipantEntitiesInfo_,
               rmw_dds_common::msg::dds_::ParticipantEntitiesInfo_PubSubType>
      infoReader(fast, "ros_discovery_info", {true, true, 1});

  // The latched graph information arrives whenever the reader matches.
  ASSERT_TRUE(infoReader.waitFor(kTimeout, [](const auto& s) { return !s.empty(); }));
  const auto infos = infoReader.snapshot();
  const HAMMER::ros2::Guid guid = cyclone.guid();
  const auto& gid = infos[0].gid_().data_();
  EXPECT_TRUE(std::equal(guid.begin(), guid.end(), gid.begin()));
  EXPECT_TRUE(std::all_of(gid.begin() + 16, gid.end(), [](unsigned char c) { return c == 0; }));
  EXPECT_EQ(fast.remoteParticipants().count(std::vector<std::uint8_t>(guid.begin(), guid.end())), 1u);
  ASSERT_EQ(infos[0].node_entities_info_seq_().size(), 1u);
  const auto& node = infos[0].node_entities_info_seq_()[0];
  EXPECT_EQ(std::string(node.node_name_().c_str()), "hammer_ros2");
  EXPECT_EQ(std::string(node.node_namespace_().c_str()), "/");
  ASSERT_EQ(node.writer_gid_seq_().size(), 1u);
  const HAMMER::ros2::Guid writer = HAMMER::ros2::Participant::guidOf(events.handle());
  EXPECT_TRUE(std::equal(writer.begin(), writer.end(), node.writer_gid_seq_()[0].data_().begin()));

  // Volatile writers: a sample reaches a reader only once both sides have
  // matched, so write until one got through, then check a fresh one.
  HAMMER::ros2::EventRecord e{"7", 12.5, "detection", "macarena", 0.75, "depth_camera_link"};
  ASSERT_TRUE(peer::retryUntil(
      kTimeout, [&] { events.publish(e); }, [&] { return !eventReader.snapshot().empty(); }));
  e.label = "the one checked";
  events.publish(e);
  ASSERT_TRUE(
      eventReader.waitFor(kTimeout, [](const auto& s) { return s.back().label_() == "the one checked"; }));
  const msg::Event_ got = eventReader.snapshot().back();
  EXPECT_EQ(got.body_id_(), "7");
  EXPECT_EQ(got.kind_(), "detection");
  EXPECT_EQ(got.confidence_(), 0.75);
  EXPECT_EQ(got.header_().stamp_().sec_(), 12);
  EXPECT_EQ(got.header_().stamp_().nanosec_(), 500000000u);
  EXPECT_EQ(got.header_().frame_id_(), "depth_camera_link");

  const std::vector<std::string> names = {"left_extended", "right_crossed"};
  const std::vector<double> values = {0.25, -1.5};
  ASSERT_TRUE(peer::retryUntil(
      kTimeout, [&] { confidences.publish("bdy", 1.0, names, values, ""); },
      [&] { return !confidenceReader.snapshot().empty(); }));
  const msg::Confidences_ c = confidenceReader.snapshot().back();
  EXPECT_EQ(c.body_id_(), "bdy");
  EXPECT_EQ(c.pair_names_(), names);
  EXPECT_EQ(c.values_(), values);

  const std::vector<std::string> joints = {"LShoulderPitch", "LShoulderRoll"};
  const std::vector<HAMMER::ros2::TrajectoryPoint> points = {{{0.1, 0.2}, 0.5}, {{0.3, 0.4}, 1.25}};
  ASSERT_TRUE(peer::retryUntil(
      kTimeout, [&] { trajectory.publish(2.0, joints, points, "torso"); },
      [&] { return !trajectoryReader.snapshot().empty(); }));
  const auto t = trajectoryReader.snapshot().back();
  EXPECT_EQ(t.joint_names_(), joints);
  ASSERT_EQ(t.points_().size(), 2u);
  EXPECT_EQ(t.points_()[1].positions_(), points[1].positions);
  EXPECT_EQ(t.points_()[1].time_from_start_().sec_(), 1);
  EXPECT_EQ(t.points_()[1].time_from_start_().nanosec_(), 250000000u);
  EXPECT_THROW(trajectory.publish(2.0, joints, {{{0.1}, 0.5}}, ""), HAMMER::UsageError);
}

TEST(Ros2Wire, FastDdsWritesMarkersCycloneReads) {
  const unsigned domain = peer::privateDomain(1);
  HAMMER::ros2::DomainOptions options;
  options.domain = domain;
  options.loopback = true;
  HAMMER::ros2::Participant cyclone(options, "enclave=/;");
  const dds_entity_t reader = cyclone.createReader(HAMMER::ros2::markerArrayType(), "rt/body_tracking_data",
                                                   HAMMER::ros2::QosProfile::rosDefault());

  peer::Participant fast(domain);
  peer::Writer<visualization_msgs::msg::dds_::MarkerArray_,
               visualization_msgs::msg::dds_::MarkerArray_PubSubType>
      writer(fast, "rt/body_tracking_data", {true, false, 10});
  ASSERT_TRUE(writer.waitForMatch(kTimeout));

  HAMMER::skeleton::Skeleton body;
  body.body = 3;
  body.set(HAMMER::skeleton::Joint::LeftElbow, {0.25, 0.5, 2.0});
  body.set(HAMMER::skeleton::Joint::Head, {-0.125, 0.75, 2.5});
  auto markers = peer::markersOf({body}, 4.033333);

  // Write until the reader has a sample (its side of the match may lag).
  std::vector<HAMMER::ros2::BodyFrame> frames;
  std::vector<std::string> problems;
  const auto deadline = std::chrono::steady_clock::now() + kTimeout;
  while (frames.empty() && std::chrono::steady_clock::now() < deadline) {
    writer.write(markers);
    dds_sleepfor(DDS_MSECS(20));
    void* samples[1] = {nullptr};
    dds_sample_info_t info;
    if (dds_take(reader, samples, &info, 1, 1) == 1) {
      if (info.valid_data) {
        frames = HAMMER::ros2::framesFromMarkers(
            *static_cast<const visualization_msgs_msg_dds__MarkerArray_*>(samples[0]), problems);
      }
      dds_return_loan(reader, samples, 1);
    }
  }
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_TRUE(problems.empty());
  EXPECT_EQ(frames[0].body, "3");
  EXPECT_EQ(frames[0].frameId, "depth_camera_link");
  EXPECT_EQ(frames[0].frame.time, 4.033333);
  EXPECT_EQ(frames[0].frame.trackedCount(), 2u);
  EXPECT_EQ(frames[0].frame[HAMMER::skeleton::Joint::LeftElbow].position,
            HAMMER::skeleton::Vector3(0.25, 0.5, 2.0));
  EXPECT_EQ(frames[0].frame[HAMMER::skeleton::Joint::Head].position,
            HAMMER::skeleton::Vector3(-0.125, 0.75, 2.5));
}

}  // namespace
