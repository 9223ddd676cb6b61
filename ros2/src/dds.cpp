#include "dds.hpp"

#include <cctype>
#include <cstring>
#include <memory>
#include <utility>

#include <dds/ddsi/ddsi_serdata.h>

namespace HAMMER {
namespace ros2 {

namespace {

std::string describeCode(int code) {
  const char* text = dds_strretcode(code);
  return text != nullptr ? text : "unknown error";
}

// dds_qos_t owned for the length of one call.
struct QosDeleter {
  void operator()(dds_qos_t* q) const { dds_delete_qos(q); }
};
using QosPtr = std::unique_ptr<dds_qos_t, QosDeleter>;

QosPtr makeQos(const QosProfile& profile) {
  QosPtr qos(dds_create_qos());
  // Both sides set every policy that differs between Cyclone DDS and Fast
  // DDS defaults (Fast DDS writers default to transient local, its readers to
  // best effort), so a profile means the same thing whoever is the peer.
  dds_qset_reliability(qos.get(), profile.reliable ? DDS_RELIABILITY_RELIABLE : DDS_RELIABILITY_BEST_EFFORT,
                       DDS_MSECS(100));
  dds_qset_durability(qos.get(),
                      profile.transientLocal ? DDS_DURABILITY_TRANSIENT_LOCAL : DDS_DURABILITY_VOLATILE);
  dds_qset_history(qos.get(), DDS_HISTORY_KEEP_LAST, static_cast<int32_t>(profile.depth));
  if (profile.livelinessLease > 0)
    dds_qset_liveliness(qos.get(), DDS_LIVELINESS_AUTOMATIC, profile.livelinessLease);
  return qos;
}

// Unicast on 127.0.0.1: the loopback interface has no multicast, so every
// participant finds the others by sending to the well-known unicast ports of
// the first participant indices on 127.0.0.1 (Fast DDS does the same with
// 127.0.0.1 as its initial peer).
std::string loopbackConfig(std::uint32_t domain) {
  return "<CycloneDDS><Domain Id=\"" + std::to_string(domain) +
         "\"><General><Interfaces><NetworkInterface address=\"127.0.0.1\"/></Interfaces>"
         "<AllowMulticast>false</AllowMulticast></General>"
         "<Discovery><ParticipantIndex>auto</ParticipantIndex><MaxAutoParticipantIndex>19</"
         "MaxAutoParticipantIndex>"
         "<Peers><Peer Address=\"127.0.0.1\"/></Peers></Discovery></Domain></CycloneDDS>";
}

}  // namespace

DdsError::DdsError(const std::string& operation, int code)
    : Error("DDS: " + operation + " failed: " + describeCode(code) + " (" + std::to_string(code) + ")"),
      operation_(operation),
      code_(code) {}

Entity::Entity(dds_entity_t handle, const char* operation) : handle_(handle) {
  if (handle < 0) {
    handle_ = 0;
    throw DdsError(operation, handle);
  }
}

Entity::~Entity() { reset(); }

Entity::Entity(Entity&& other) noexcept : handle_(std::exchange(other.handle_, 0)) {}

Entity& Entity::operator=(Entity&& other) noexcept {
  if (this != &other) {
    reset();
    handle_ = std::exchange(other.handle_, 0);
  }
  return *this;
}

void Entity::reset() {
  if (handle_ > 0) dds_delete(handle_);
  handle_ = 0;
}

std::string QosProfile::describe() const {
  return std::string(reliable ? "reliable" : "best effort") + ", " +
         (transientLocal ? "transient local" : "volatile") + ", keep last " + std::to_string(depth);
}

std::string ddsTopicName(const std::string& rosTopic) {
  std::string name = rosTopic;
  if (!name.empty() && name[0] == '/') name.erase(0, 1);
  if (name.empty()) throw UsageError("empty ROS topic name \"" + rosTopic + "\"");
  if (name.back() == '/') throw UsageError("ROS topic name \"" + rosTopic + "\" ends with '/'");
  for (std::size_t i = 0; i < name.size(); ++i) {
    const unsigned char c = static_cast<unsigned char>(name[i]);
    if (c == '/' && i > 0 && name[i - 1] == '/')
      throw UsageError("ROS topic name \"" + rosTopic + "\" has \"//\"");
    if (std::isalnum(c) == 0 && c != '_' && c != '/') {
      throw UsageError("ROS topic name \"" + rosTopic + "\" has the character '" + std::string(1, name[i]) +
                       "' (only letters, digits, '_' and '/' are allowed)");
    }
  }
  return "rt/" + name;
}

Participant::Participant(const DomainOptions& options, const std::string& userData) {
  if (options.domain > 232) {
    throw UsageError("DDS domain id " + std::to_string(options.domain) + " is out of range (0..232)");
  }
  if (options.loopback) {
    domain_ = Entity(dds_create_domain(options.domain, loopbackConfig(options.domain).c_str()),
                     "dds_create_domain");
  }
  QosPtr qos(dds_create_qos());
  dds_qset_userdata(qos.get(), userData.data(), userData.size());
  // Cyclone DDS takes a participant's lease from its liveliness QoS.
  if (options.leaseSeconds > 0) {
    dds_qset_liveliness(qos.get(), DDS_LIVELINESS_AUTOMATIC,
                        static_cast<dds_duration_t>(options.leaseSeconds * 1e9));
  }
  participant_ = Entity(dds_create_participant(options.domain, qos.get(), nullptr), "dds_create_participant");
}

dds_entity_t Participant::topic(const dds_topic_descriptor_t& type, const std::string& name) {
  const auto it = topics_.find(name);
  if (it != topics_.end()) return it->second;
  const dds_entity_t t = dds_create_topic(participant_.get(), &type, name.c_str(), nullptr, nullptr);
  if (t < 0) throw DdsError("dds_create_topic " + name + " (" + type.m_typename + ")", t);
  topics_.emplace(name, t);
  return t;
}

dds_entity_t Participant::createWriter(const dds_topic_descriptor_t& type, const std::string& topicName,
                                       const QosProfile& qos) {
  const QosPtr q = makeQos(qos);
  const dds_entity_t w = dds_create_writer(participant_.get(), topic(type, topicName), q.get(), nullptr);
  if (w < 0) throw DdsError("dds_create_writer " + topicName, w);
  return w;
}

dds_entity_t Participant::createReader(const dds_topic_descriptor_t& type, const std::string& topicName,
                                       const QosProfile& qos) {
  const QosPtr q = makeQos(qos);
  const dds_entity_t r = dds_create_reader(participant_.get(), topic(type, topicName), q.get(), nullptr);
  if (r < 0) throw DdsError("dds_create_reader " + topicName, r);
  return r;
}

Guid Participant::guidOf(dds_entity_t entity) {
  dds_guid_t g;
  const dds_return_t rc = dds_get_guid(entity, &g);
  if (rc != DDS_RETCODE_OK) throw DdsError("dds_get_guid", rc);
  Guid out;
  static_assert(sizeof g.v == 16, "a DDS GUID has 16 bytes");
  std::memcpy(out.data(), g.v, out.size());
  return out;
}

bool SerializedSample::deserialize(void* sample) const {
  return serdata_ != nullptr && ddsi_serdata_to_sample(serdata_, sample, nullptr, nullptr);
}

void takeAllSerialized(dds_entity_t reader, const std::function<void(const SerializedSample&)>& use) {
  for (;;) {
    struct ddsi_serdata* samples[kTakeBatch] = {nullptr};
    dds_sample_info_t infos[kTakeBatch];
    const dds_return_t n = dds_takecdr(reader, samples, kTakeBatch, infos, DDS_ANY_STATE);
    if (n < 0) throw DdsError("dds_takecdr", n);
    if (n == 0) return;
    // Each sample taken holds a reference, released here whatever use() does.
    struct References {
      struct ddsi_serdata** samples;
      dds_return_t n;
      ~References() {
        for (dds_return_t i = 0; i < n; ++i) {
          if (samples[i] != nullptr) ddsi_serdata_unref(samples[i]);
        }
      }
    } references{samples, n};
    for (dds_return_t i = 0; i < n; ++i) {
      if (!infos[i].valid_data || samples[i] == nullptr) continue;
      SerializedSample s;
      s.serdata_ = samples[i];
      const std::size_t size = ddsi_serdata_size(samples[i]);
      ddsrt_iovec_t ref;
      struct ddsi_serdata* held = ddsi_serdata_to_ser_ref(samples[i], 0, size, &ref);
      struct Unref {
        struct ddsi_serdata* held;
        ddsrt_iovec_t* ref;
        ~Unref() {
          if (held != nullptr) ddsi_serdata_to_ser_unref(held, ref);
        }
      } unref{held, &ref};
      if (held != nullptr && static_cast<std::size_t>(ref.iov_len) == size) {
        s.data_ = static_cast<const unsigned char*>(ref.iov_base);
        s.size_ = size;
      }
      use(s);
    }
    if (n < static_cast<dds_return_t>(kTakeBatch)) return;
  }
}

void write(dds_entity_t writer, const void* sample, const char* what) {
  const dds_return_t rc = dds_write(writer, sample);
  if (rc != DDS_RETCODE_OK) throw DdsError(std::string("dds_write ") + what, rc);
}

}  // namespace ros2
}  // namespace HAMMER
