#pragma once

/** @file
 * Bridges that share the tracked bodies (--group NAME): every bridge of a
 * group reads the same input, and each body is recognised by exactly one
 * live member, chosen by rendezvous hashing of the body id over the live
 * members (the member with the highest hash of (member, body) owns it), so
 * that a member joining or leaving moves only the bodies it takes or had.
 *
 *     bridge A ─┐  hammer_group_members (DDS, keyed by member,   ┌─ bridge A: owns bodies 3, 7, ...
 *     bridge B ─┼─ reliable, transient local, liveliness         ├─ bridge B: owns bodies 1, 12, ...
 *     bridge C ─┘  AUTOMATIC with the lease)                     └─ bridge C: owns ...
 *
 * Membership and liveliness are DDS's own: each member writes one sample
 * (its id) on the members topic, with liveliness AUTOMATIC and the lease
 * (--lease, default 1 s) as the writer's lease and its participant's. A
 * member that leaves disposes of its sample when its participant goes; one
 * that dies (SIGKILL, a cut cable) stops asserting its liveliness, and after
 * the lease its instance is no longer alive at the others, which then own
 * its bodies (within the lease plus DDS's detection, two leases at most).
 *
 * Moves without duplicates: a member counts the others as soon as it sees
 * them alive, but itself only once it has been in the group for one lease.
 * When a member joins, the others release the bodies it will own as soon
 * as they see it (the bridge retires them, label `requested`), and the
 * newcomer takes them one lease later (`entered`): a moving body has a gap
 * of up to one lease, never two owners. A member that dies leaves a gap of
 * up to two leases, then its bodies enter at their new owners.
 *
 * Thread safety: one thread (the bridge's DDS thread) uses a Group.
 */

#include <chrono>
#include <cstdint>
#include <map>
#include <set>
#include <string>
#include <unordered_map>

#include "dds.hpp"

namespace HAMMER {
namespace ros2 {

/** The DDS topic of the members (not a ROS topic: ROS 2 tools do not list it). */
constexpr const char* kMembersTopic = "hammer_group_members";

/**
 * The owner of @p body among @p members ("node@guid") by rendezvous hashing
 * of the node's name and the body id (empty if no members).
 */
std::string rendezvousOwner(const std::set<std::string>& members, const std::string& body);

/** One bridge's membership of a group (see the file comment). */
class Group {
 public:
  typedef std::chrono::steady_clock Clock;
  /**
   * Joins group @p name as @p member (unique: the node and its participant's
   * GUID) and announces it.
   * @throws DdsError, UsageError (empty name, lease not positive)
   */
  Group(Participant& participant, const std::string& name, const std::string& member, double leaseSeconds);

  /** The members reader (to wait on: data available). */
  dds_entity_t reader() const { return reader_; }
  /** Takes the members' samples and instance changes; true if the members changed. */
  bool update();
  /** True once this member counts itself (one lease after joining). */
  bool settled(Clock::time_point now) const { return now >= settledAt_; }
  /** When this member counts itself. */
  Clock::time_point settledAt() const { return settledAt_; }
  /**
   * True if this member owns @p body now. Remembered per body until the
   * members change (a frame's bodies are looked up as it arrives).
   */
  bool owns(const std::string& body, Clock::time_point now) const;
  /** The members counted now, this one included once settled. */
  std::set<std::string> members(Clock::time_point now) const;
  const std::string& member() const { return member_; }
  const std::string& name() const { return name_; }

 private:
  std::string name_;
  std::string member_;
  dds_entity_t writer_ = 0;
  dds_entity_t reader_ = 0;
  Clock::time_point settledAt_;
  std::map<dds_instance_handle_t, std::string> instances_;  // alive instances of other members
  // owns() of each body since the members last changed; valid once settled.
  mutable bool ownersValid_ = false;
  mutable std::set<std::string> counted_;
  mutable std::unordered_map<std::string, bool> owners_;
};

}  // namespace ros2
}  // namespace HAMMER
