#pragma once

/** @file
 * The little of Cyclone DDS's C API the bridge needs, with ROS 2's
 * conventions on the wire (docs/ros2.md):
 * - ROS topic `/a/b` is DDS topic `rt/a/b`;
 * - message `pkg/msg/Type` is DDS type `pkg::msg::dds_::Type_` (the
 *   descriptors idlc generates from ros2/idl carry that name);
 * - QoS is always set explicitly: ROS 2's default profile (reliable,
 *   volatile, keep last 10), its sensor-data profile (best effort, keep
 *   last 5), and the transient-local profile of `ros_discovery_info`.
 *
 * Thread safety: Cyclone DDS entities may be used from any thread; a
 * Participant is built and destroyed on one thread, its writers may be
 * written from several at once (Cyclone serialises them).
 */

#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <map>
#include <string>

#include <dds/dds.h>

#include <hammer/errors.hpp>

namespace HAMMER {
namespace ros2 {

/** A Cyclone DDS call failed; carries the operation and the DDS return code. */
class DdsError : public Error {
 public:
  DdsError(const std::string& operation, int code);
  const std::string& operation() const { return operation_; }
  int code() const { return code_; }

 private:
  std::string operation_;
  int code_;
};

/** Owns one DDS entity (deleting it deletes the entities it created); move-only. */
class Entity {
 public:
  Entity() = default;
  /** Takes @p handle; @throws DdsError naming @p operation if it is a DDS error code. */
  Entity(dds_entity_t handle, const char* operation);
  ~Entity();
  Entity(Entity&& other) noexcept;
  Entity& operator=(Entity&& other) noexcept;
  Entity(const Entity&) = delete;
  Entity& operator=(const Entity&) = delete;

  dds_entity_t get() const { return handle_; }
  explicit operator bool() const { return handle_ > 0; }
  /** Deletes the entity now (no-op if empty). */
  void reset();

 private:
  dds_entity_t handle_ = 0;
};

/** Reliability and durability of a reader or writer. */
struct QosProfile {
  bool reliable = true;         ///< RELIABLE, else BEST_EFFORT
  bool transientLocal = false;  ///< TRANSIENT_LOCAL, else VOLATILE
  std::uint32_t depth = 10;     ///< KEEP_LAST depth
  /** LIVELINESS AUTOMATIC with this lease (nanoseconds); 0: DDS's default (infinite). */
  std::int64_t livelinessLease = 0;

  /** ROS 2's rmw_qos_profile_default: reliable, volatile, keep last 10. */
  static QosProfile rosDefault(std::uint32_t depth = 10) { return {true, false, depth, 0}; }
  /** ROS 2's rmw_qos_profile_sensor_data: best effort, volatile, keep last 5. */
  static QosProfile sensorData(std::uint32_t depth = 5) { return {false, false, depth, 0}; }
  /** What ROS 2 uses for ros_discovery_info: reliable, transient local, keep last 1. */
  static QosProfile latched() { return {true, true, 1, 0}; }
  /** "reliable, volatile, keep last 10" */
  std::string describe() const;
};

/** Where a participant looks for peers. */
struct DomainOptions {
  std::uint32_t domain = 0;  ///< DDS domain id = ROS_DOMAIN_ID (0..232)
  /**
   * Talk on 127.0.0.1 only, without multicast: discovery is unicast to
   * 127.0.0.1 (the ports of participant indices 0..19). Otherwise Cyclone
   * DDS's own configuration applies (CYCLONEDDS_URI, multicast discovery),
   * as for a ROS 2 node on rmw_cyclonedds_cpp.
   */
  bool loopback = false;
  /**
   * The participant's lease (seconds): how long peers keep it after its
   * last sign of life; 0: Cyclone DDS's default (10 s).
   */
  double leaseSeconds = 0;
};

/** A 16-byte DDS GUID (participant prefix + entity id), as ROS 2 stores it in a Gid. */
using Guid = std::array<std::uint8_t, 16>;

/**
 * ROS topic name → DDS topic name: "/hammer/events" → "rt/hammer/events".
 * A relative name is taken from the root namespace ("a" → "rt/a").
 * @throws UsageError if @p rosTopic is empty, ends with '/', has "//", or
 *   has a character ROS 2 does not allow (alphanumerics, '_', '/')
 */
std::string ddsTopicName(const std::string& rosTopic);

/**
 * One DomainParticipant and the topics, readers and writers it creates.
 * Destroying it deletes them all (Cyclone deletes children with their parent).
 */
class Participant {
 public:
  /**
   * @param userData the participant's USER_DATA ("enclave=/;" for a ROS 2 node)
   * @throws DdsError if the domain or the participant cannot be created
   */
  Participant(const DomainOptions& options, const std::string& userData);

  dds_entity_t handle() const { return participant_.get(); }
  /** The participant's GUID. */
  Guid guid() const { return guidOf(participant_.get()); }

  /** A writer on DDS topic @p topic of @p type; @throws DdsError */
  dds_entity_t createWriter(const dds_topic_descriptor_t& type, const std::string& topic,
                            const QosProfile& qos);
  /** A reader on DDS topic @p topic of @p type; @throws DdsError */
  dds_entity_t createReader(const dds_topic_descriptor_t& type, const std::string& topic,
                            const QosProfile& qos);

  /** The GUID of any entity; @throws DdsError */
  static Guid guidOf(dds_entity_t entity);

 private:
  dds_entity_t topic(const dds_topic_descriptor_t& type, const std::string& name);

  Entity domain_;       // only with DomainOptions::loopback
  Entity participant_;  // deleted before the domain (members die in reverse order)
  std::map<std::string, dds_entity_t> topics_;
};

/** Samples taken per dds_take by takeAll(); it takes again until the reader is empty. */
constexpr uint32_t kTakeBatch = 16;

/**
 * Takes every sample of @p reader (of generated C type @p T) and calls
 * @p use on each valid one; the loan is returned even if @p use throws.
 * @throws DdsError if dds_take fails
 */
template <typename T, typename Use>
void takeAll(dds_entity_t reader, Use&& use) {
  for (;;) {
    void* samples[kTakeBatch] = {nullptr};
    dds_sample_info_t infos[kTakeBatch];
    const dds_return_t n = dds_take(reader, samples, infos, kTakeBatch, kTakeBatch);
    if (n < 0) throw DdsError("dds_take", n);
    if (n == 0) return;
    struct Loan {
      dds_entity_t reader;
      void** samples;
      dds_return_t n;
      ~Loan() { dds_return_loan(reader, samples, n); }
    } loan{reader, samples, n};
    for (dds_return_t i = 0; i < n; ++i) {
      if (infos[i].valid_data) use(*static_cast<const T*>(samples[i]));
    }
    if (n < static_cast<dds_return_t>(kTakeBatch)) return;
  }
}

/**
 * One sample as it arrived, still serialized: the reader of a large
 * message picks out what it needs without Cyclone DDS building the whole
 * C struct (every string and sequence allocated, then freed). Valid for the
 * call of takeAllSerialized() that hands it out.
 */
class SerializedSample {
 public:
  /**
   * The CDR encapsulation header (4 bytes) and the data after it; null if
   * Cyclone DDS does not hold the sample in one piece.
   */
  const unsigned char* data() const { return data_; }
  std::size_t size() const { return size_; }
  /**
   * Cyclone DDS's own deserialization into @p sample, a zeroed generated C
   * struct of the reader's type (free it with dds_sample_free(...,
   * DDS_FREE_CONTENTS)); false if it fails.
   */
  bool deserialize(void* sample) const;

 private:
  friend void takeAllSerialized(dds_entity_t, const std::function<void(const SerializedSample&)>&);
  SerializedSample() = default;
  struct ddsi_serdata* serdata_ = nullptr;
  const unsigned char* data_ = nullptr;
  std::size_t size_ = 0;
};

/**
 * Takes every sample of @p reader in its serialized form and calls @p use
 * on each valid one; every sample is released even if @p use throws.
 * @throws DdsError if dds_takecdr fails
 */
void takeAllSerialized(dds_entity_t reader, const std::function<void(const SerializedSample&)>& use);

/**
 * Writes @p sample (a generated C type of @p writer's topic).
 * @throws DdsError naming @p what if the write fails
 */
void write(dds_entity_t writer, const void* sample, const char* what);

}  // namespace ros2
}  // namespace HAMMER
