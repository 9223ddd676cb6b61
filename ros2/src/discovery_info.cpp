#include "discovery_info.hpp"

#include <cstring>

#include "rmw_dds_common/msg/dds_/ParticipantEntitiesInfo_.h"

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

DiscoveryInfo::DiscoveryInfo(Participant& participant, const std::string& nodeNamespace,
                             const std::string& nodeName)
    : participant_(participant), namespace_(nodeNamespace), name_(nodeName) {
  char probe[257];
  copyBounded(probe, namespace_, "node namespace");
  copyBounded(probe, name_, "node name");
  writer_ = participant_.createWriter(rmw_dds_common_msg_dds__ParticipantEntitiesInfo__desc,
                                      kDiscoveryInfoTopic, QosProfile::latched());
}

DiscoveryInfo::Gid DiscoveryInfo::gidOf(const Guid& guid) {
  Gid gid{};
  std::memcpy(gid.data(), guid.data(), guid.size());
  return gid;
}

namespace {

std::vector<rmw_dds_common_msg_dds__Gid_> wireGids(const std::vector<DiscoveryInfo::Gid>& gids) {
  static_assert(sizeof(rmw_dds_common_msg_dds__Gid_) == sizeof(DiscoveryInfo::Gid), "a Gid is its 24 bytes");
  std::vector<rmw_dds_common_msg_dds__Gid_> out(gids.size());
  for (std::size_t i = 0; i < gids.size(); ++i) std::memcpy(out[i].data_, gids[i].data(), gids[i].size());
  return out;
}

}  // namespace

void DiscoveryInfo::addReader(dds_entity_t reader) { readers_.push_back(gidOf(Participant::guidOf(reader))); }

void DiscoveryInfo::addWriter(dds_entity_t writer) { writers_.push_back(gidOf(Participant::guidOf(writer))); }

void DiscoveryInfo::publish() {
  rmw_dds_common_msg_dds__NodeEntitiesInfo_ node;
  copyBounded(node.node_namespace_, namespace_, "node namespace");
  copyBounded(node.node_name_, name_, "node name");
  // The sequences borrow the vectors' storage: dds_write serialises the
  // sample before returning and never frees a buffer without _release.
  std::vector<rmw_dds_common_msg_dds__Gid_> readers = wireGids(readers_);
  std::vector<rmw_dds_common_msg_dds__Gid_> writers = wireGids(writers_);
  node.reader_gid_seq_ = {static_cast<uint32_t>(readers.size()), static_cast<uint32_t>(readers.size()),
                          readers.data(), false};
  node.writer_gid_seq_ = {static_cast<uint32_t>(writers.size()), static_cast<uint32_t>(writers.size()),
                          writers.data(), false};
  rmw_dds_common_msg_dds__ParticipantEntitiesInfo_ info;
  const Gid own = gidOf(participant_.guid());
  std::memcpy(info.gid_.data_, own.data(), own.size());
  info.node_entities_info_seq_ = {1, 1, &node, false};
  write(writer_, &info, kDiscoveryInfoTopic);
}

}  // namespace ros2
}  // namespace HAMMER
