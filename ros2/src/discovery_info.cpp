#include "discovery_info.hpp"

#include <cstring>

namespace HAMMER {
namespace ros2 {

namespace {

void copyBounded(char (&target)[257], const std::string& value, const char* what) {
  if (value.size() > 256) {
    throw UsageError(std::string(what) + " \"" + value + "\" is longer than 256 characters");
  }
  std::memset(target, 0, sizeof target);
  std::memcpy(target, value.data(), value.size());
}

}  // namespace

DiscoveryInfo::DiscoveryInfo(Participant& participant, const std::string& nodeNamespace, const std::string& nodeName)
    : participant_(participant), namespace_(nodeNamespace), name_(nodeName) {
  char probe[257];
  copyBounded(probe, namespace_, "node namespace");
  copyBounded(probe, name_, "node name");
  writer_ = participant_.createWriter(rmw_dds_common_msg_dds__ParticipantEntitiesInfo__desc, kDiscoveryInfoTopic,
                                      QosProfile::latched());
}

rmw_dds_common_msg_dds__Gid_ DiscoveryInfo::gidOf(const Guid& guid) {
  rmw_dds_common_msg_dds__Gid_ gid;
  static_assert(sizeof gid.data_ == 24, "ROS 2 Humble's Gid has 24 bytes");
  std::memset(gid.data_, 0, sizeof gid.data_);
  std::memcpy(gid.data_, guid.data(), guid.size());
  return gid;
}

void DiscoveryInfo::addReader(dds_entity_t reader) { readers_.push_back(gidOf(Participant::guidOf(reader))); }

void DiscoveryInfo::addWriter(dds_entity_t writer) { writers_.push_back(gidOf(Participant::guidOf(writer))); }

void DiscoveryInfo::publish() {
  rmw_dds_common_msg_dds__NodeEntitiesInfo_ node;
  copyBounded(node.node_namespace_, namespace_, "node namespace");
  copyBounded(node.node_name_, name_, "node name");
  // The sequences borrow the vectors' storage: dds_write serialises the
  // sample before returning and never frees a buffer without _release.
  node.reader_gid_seq_ = {static_cast<uint32_t>(readers_.size()), static_cast<uint32_t>(readers_.size()),
                          readers_.data(), false};
  node.writer_gid_seq_ = {static_cast<uint32_t>(writers_.size()), static_cast<uint32_t>(writers_.size()),
                          writers_.data(), false};
  rmw_dds_common_msg_dds__ParticipantEntitiesInfo_ info;
  info.gid_ = gidOf(participant_.guid());
  info.node_entities_info_seq_ = {1, 1, &node, false};
  write(writer_, &info, kDiscoveryInfoTopic);
}

}  // namespace ros2
}  // namespace HAMMER
