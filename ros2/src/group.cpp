#include "group.hpp"

#include "hammer_group/msg/dds_/Member_.h"

namespace HAMMER {
namespace ros2 {

namespace {

// FNV-1a, 64 bits: the same on every machine, which std::hash is not.
std::uint64_t fnv1a(const std::string& text) {
  std::uint64_t h = 14695981039346656037ull;
  for (const unsigned char c : text) {
    h ^= c;
    h *= 1099511628211ull;
  }
  // A final mix spreads ids that differ in their last character only.
  h ^= h >> 33;
  h *= 0xff51afd7ed558ccdull;
  h ^= h >> 33;
  return h;
}

}  // namespace

std::string rendezvousOwner(const std::set<std::string>& members, const std::string& body) {
  std::string best;
  std::uint64_t bestHash = 0;
  for (const std::string& m : members) {
    // The node's name alone is hashed, so that the same bridges share the
    // bodies the same way after a restart; two members of one name (a
    // mistake, as in ROS 2) tie, and the lower id wins.
    const std::uint64_t h = fnv1a(m.substr(0, m.find('@')) + '\n' + body);
    if (best.empty() || h > bestHash || (h == bestHash && m < best)) {
      best = m;
      bestHash = h;
    }
  }
  return best;
}

Group::Group(Participant& participant, const std::string& name, const std::string& member,
             double leaseSeconds)
    : name_(name), member_(member) {
  if (name.empty()) throw UsageError("a group needs a name");
  if (!(leaseSeconds > 0)) throw UsageError("the group's lease must be positive");
  const auto lease = std::chrono::nanoseconds(static_cast<std::int64_t>(leaseSeconds * 1e9));
  QosProfile writerQos = QosProfile::latched();
  writerQos.livelinessLease = lease.count();
  writer_ = participant.createWriter(hammer_group_msg_dds__Member__desc, kMembersTopic, writerQos);
  reader_ =
      participant.createReader(hammer_group_msg_dds__Member__desc, kMembersTopic, QosProfile::latched());
  const dds_return_t rc = dds_set_status_mask(reader_, DDS_DATA_AVAILABLE_STATUS);
  if (rc != DDS_RETCODE_OK) throw DdsError("dds_set_status_mask", rc);
  settledAt_ = Clock::now() + lease;
  hammer_group_msg_dds__Member_ sample;
  sample.group_ = const_cast<char*>(name_.c_str());
  sample.id_ = const_cast<char*>(member_.c_str());
  sample.node_ = const_cast<char*>("");
  write(writer_, &sample, kMembersTopic);
}

bool Group::update() {
  bool changed = false;
  for (;;) {
    void* samples[16] = {nullptr};
    dds_sample_info_t infos[16];
    const dds_return_t n = dds_take(reader_, samples, infos, 16, 16);
    if (n < 0) throw DdsError("dds_take " + std::string(kMembersTopic), n);
    if (n == 0) break;
    for (dds_return_t i = 0; i < n; ++i) {
      const dds_instance_handle_t handle = infos[i].instance_handle;
      if (infos[i].instance_state == DDS_IST_ALIVE) {
        if (!infos[i].valid_data) continue;
        const auto& m = *static_cast<const hammer_group_msg_dds__Member_*>(samples[i]);
        if (m.group_ == nullptr || m.id_ == nullptr || name_ != m.group_ || member_ == m.id_) continue;
        changed = instances_.emplace(handle, m.id_).second || changed;
      } else {
        // Disposed (the member left) or without a live writer (it died): no longer a member.
        changed = instances_.erase(handle) > 0 || changed;
      }
    }
    dds_return_loan(reader_, samples, n);
    if (n < 16) break;
  }
  if (changed) ownersValid_ = false;
  return changed;
}

std::set<std::string> Group::members(Clock::time_point now) const {
  std::set<std::string> out;
  for (const auto& i : instances_) out.insert(i.second);
  if (settled(now)) out.insert(member_);
  return out;
}

bool Group::owns(const std::string& body, Clock::time_point now) const {
  if (!settled(now)) return false;
  // Bodies come and go (ROS4HRI ids are new for each person): a bound keeps the memory flat.
  constexpr std::size_t kRemembered = 4096;
  if (!ownersValid_ || owners_.size() >= kRemembered) {
    counted_ = members(now);
    owners_.clear();
    ownersValid_ = true;
  }
  const auto known = owners_.find(body);
  if (known != owners_.end()) return known->second;
  const bool own = rendezvousOwner(counted_, body) == member_;
  owners_.emplace(body, own);
  return own;
}

}  // namespace ros2
}  // namespace HAMMER
