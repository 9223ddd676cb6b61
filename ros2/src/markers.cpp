#include "markers.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <iterator>
#include <map>
#include <utility>

#include "hammer_msgs/msg/dds_/Skeleton_.h"
#include "visualization_msgs/msg/dds_/MarkerArray_.h"

namespace HAMMER {
namespace ros2 {

namespace {

using skeleton::Joint;

constexpr uint32_t kNanosecondsPerSecond = 1000000000u;

AzureKinectJoint mapped(const char* name, Joint joint) { return {name, true, joint}; }
AzureKinectJoint unmapped(const char* name) { return {name, false, Joint::Head}; }

std::string number(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%g", v);
  return buffer;
}

// Empty if @p p is usable, else why not.
std::string positionProblem(const skeleton::Vector3& p) {
  const std::string text = "(" + number(p.x) + ", " + number(p.y) + ", " + number(p.z) + ")";
  if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
    return "position " + text + " is not finite";
  if (std::fabs(p.x) > kMaxCoordinate || std::fabs(p.y) > kMaxCoordinate || std::fabs(p.z) > kMaxCoordinate) {
    return "position " + text + " is out of range (more than " + number(kMaxCoordinate) + " m)";
  }
  return "";
}

const char* text(const char* s) { return s != nullptr ? s : ""; }

bool parseDecimal(const std::string& s, std::int64_t& value) {
  if (s.empty() || s.size() > 18) return false;
  for (const char c : s) {
    if (c < '0' || c > '9') return false;
  }
  if (s.size() > 1 && s[0] == '0') return false;  // "007" would not round-trip
  value = std::strtoll(s.c_str(), nullptr, 10);
  return true;
}

}  // namespace

const std::array<AzureKinectJoint, kAzureKinectJointCount>& azureKinectJoints() {
  // k4abt_joint_id_t, in the SDK's order. The SDK names joints from the
  // person's own point of view, as HAMMER does. Its NECK is the joint the
  // Kinect v1 calls shoulder centre (NITE's "neck"), and SPINE_NAVEL the
  // one it calls spine (NITE's "torso"); the chest, clavicles, hand tips,
  // thumbs and face points have no HAMMER joint.
  static const std::array<AzureKinectJoint, kAzureKinectJointCount> table = {{
      mapped("PELVIS", Joint::HipCenter),
      mapped("SPINE_NAVEL", Joint::Spine),
      unmapped("SPINE_CHEST"),
      mapped("NECK", Joint::ShoulderCenter),
      unmapped("CLAVICLE_LEFT"),
      mapped("SHOULDER_LEFT", Joint::LeftShoulder),
      mapped("ELBOW_LEFT", Joint::LeftElbow),
      mapped("WRIST_LEFT", Joint::LeftWrist),
      mapped("HAND_LEFT", Joint::LeftHand),
      unmapped("HANDTIP_LEFT"),
      unmapped("THUMB_LEFT"),
      unmapped("CLAVICLE_RIGHT"),
      mapped("SHOULDER_RIGHT", Joint::RightShoulder),
      mapped("ELBOW_RIGHT", Joint::RightElbow),
      mapped("WRIST_RIGHT", Joint::RightWrist),
      mapped("HAND_RIGHT", Joint::RightHand),
      unmapped("HANDTIP_RIGHT"),
      unmapped("THUMB_RIGHT"),
      mapped("HIP_LEFT", Joint::LeftHip),
      mapped("KNEE_LEFT", Joint::LeftKnee),
      mapped("ANKLE_LEFT", Joint::LeftAnkle),
      mapped("FOOT_LEFT", Joint::LeftFoot),
      mapped("HIP_RIGHT", Joint::RightHip),
      mapped("KNEE_RIGHT", Joint::RightKnee),
      mapped("ANKLE_RIGHT", Joint::RightAnkle),
      mapped("FOOT_RIGHT", Joint::RightFoot),
      mapped("HEAD", Joint::Head),
      unmapped("NOSE"),
      unmapped("EYE_LEFT"),
      unmapped("EAR_LEFT"),
      unmapped("EYE_RIGHT"),
      unmapped("EAR_RIGHT"),
  }};
  return table;
}

std::int64_t BodyIds::toHammer(const std::string& name) {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto it = ids_.find(name);
  if (it != ids_.end()) return it->second;
  std::int64_t id = 0;
  if (!parseDecimal(name, id)) id = next_++;
  ids_.emplace(name, id);
  names_.emplace(id, name);
  return id;
}

std::string BodyIds::toRos(std::int64_t id) const {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto it = names_.find(id);
  return it != names_.end() ? it->second : std::to_string(id);
}

const dds_topic_descriptor_t& markerArrayType() { return visualization_msgs_msg_dds__MarkerArray__desc; }

const dds_topic_descriptor_t& skeletonType() { return hammer_msgs_msg_dds__Skeleton__desc; }

bool secondsOf(int32_t sec, uint32_t nanosec, double& seconds) {
  if (nanosec >= kNanosecondsPerSecond) return false;
  // One correctly rounded division of exact integers: the nearest double to
  // the time, the same value a recording's decimal text parses to.
  seconds = static_cast<double>(static_cast<long long>(sec) * 1000000000LL + nanosec) / 1e9;
  return true;
}

namespace {

// One marker's fields that decide where its joint goes.
struct MarkerHead {
  uint32_t index;  // in the message
  int32_t id;
  int32_t action;
  int32_t sec;
  uint32_t nanosec;
  const char* frameId;  // not necessarily NUL-terminated
  std::size_t frameIdSize;
};

bool usablePosition(double x, double y, double z) {
  return std::isfinite(x) && std::isfinite(y) && std::isfinite(z) && std::fabs(x) <= kMaxCoordinate &&
         std::fabs(y) <= kMaxCoordinate && std::fabs(z) <= kMaxCoordinate;
}

// The frames of one MarkerArray, built marker by marker: the rules and the
// reports of framesFromMarkers, whether the markers come from the C struct
// or straight from the serialized message.
class MarkerFrames {
 public:
  MarkerFrames(std::vector<std::string>& problems, const BodyFilter& wanted)
      : problems_(problems), wanted_(wanted) {}

  // The frame and joint marker @p m sets, or null if it sets none (ignored, refused or reported).
  skeleton::Skeleton* target(const MarkerHead& m, const AzureKinectJoint*& joint) {
    if (m.action != 0) return nullptr;  // DELETE / DELETEALL carry no joint
    if (m.id < 0) {
      problems_.push_back(where(m) + ": negative id");
      return nullptr;
    }
    const long body = m.id / kMarkerIdsPerBody;
    const int jointIndex = m.id % kMarkerIdsPerBody;
    if (jointIndex >= kAzureKinectJointCount) {
      problems_.push_back(where(m) + ": joint index " + std::to_string(jointIndex) +
                          " is not an Azure Kinect joint (0.." + std::to_string(kAzureKinectJointCount - 1) +
                          ")");
      return nullptr;
    }
    auto found = slot_.find(body);
    if (found == slot_.end()) found = slot_.emplace(body, open(m, body)).first;
    if (found->second == kSkipped) return nullptr;
    joint = &azureKinectJoints()[static_cast<std::size_t>(jointIndex)];
    if (!joint->mapped) return nullptr;
    return &frames_[found->second].frame;
  }

  // Sets the joint target() gave, at the message's position (x, y, z).
  void set(const MarkerHead& m, const AzureKinectJoint& joint, skeleton::Skeleton& frame, double x, double y,
           double z) {
    // Checked as the message has it, so that the report shows the values sent.
    if (!usablePosition(x, y, z)) {
      problems_.push_back(where(m) + ", body " + std::to_string(m.id / kMarkerIdsPerBody) + " " + joint.name +
                          ": " + positionProblem(skeleton::Vector3(x, y, z)) + "; joint left untracked");
      return;
    }
    if (frame.has(joint.joint)) {
      problems_.push_back(where(m) + ", body " + std::to_string(m.id / kMarkerIdsPerBody) + " " + joint.name +
                          ": duplicate joint; the later marker is used");
    }
    frame.set(joint.joint, skeleton::Vector3(-x, -y, z));
  }

  std::vector<BodyFrame> take() { return std::move(frames_); }

 private:
  static constexpr std::size_t kSkipped = static_cast<std::size_t>(-1);

  static std::string where(const MarkerHead& m) {
    return "marker " + std::to_string(m.index) + " (id " + std::to_string(m.id) + ")";
  }

  // The slot of a body first seen in marker @p m, or kSkipped.
  std::size_t open(const MarkerHead& m, long body) {
    BodyFrame f;
    f.body = std::to_string(body);
    if (wanted_ && !wanted_(f.body)) return kSkipped;
    if (!secondsOf(m.sec, m.nanosec, f.frame.time)) {
      problems_.push_back(where(m) + ": header stamp nanosec " + std::to_string(m.nanosec) +
                          " is not below 10^9; body " + std::to_string(body) + " skipped");
      return kSkipped;
    }
    f.frameId.assign(m.frameId, m.frameIdSize);
    frames_.push_back(std::move(f));
    return frames_.size() - 1;
  }

  std::vector<std::string>& problems_;
  const BodyFilter& wanted_;
  std::vector<BodyFrame> frames_;
  std::map<long, std::size_t> slot_;  // body id → index in frames_, or kSkipped
};

// Reads plain CDR (XCDR1) in place: primitives aligned to their size,
// offsets counted from the end of the encapsulation header. Every read is
// bounds-checked; a failed one leaves ok() false for good.
class CdrReader {
 public:
  CdrReader(const unsigned char* data, std::size_t size) : data_(data), size_(size) {}

  bool ok() const { return ok_; }

  template <typename T>
  T read() {
    T value{};
    if (!reserve(sizeof(T), sizeof(T))) return value;
    std::memcpy(&value, data_ + at_, sizeof(T));
    at_ += sizeof(T);
    return value;
  }
  // @p count values of @p size bytes each.
  void skip(std::size_t size, std::size_t count = 1) {
    if (reserve(size, size * count)) at_ += size * count;
  }
  // A string: where its characters start and how many (without the NUL).
  const char* string(std::size_t& length) {
    length = 0;
    const uint32_t n = read<uint32_t>();
    if (!reserve(1, n)) return "";
    const char* text = reinterpret_cast<const char*>(data_ + at_);
    at_ += n;
    if (n == 0) return "";
    if (text[n - 1] != '\0') ok_ = false;
    length = n - 1;
    return text;
  }
  void skipString() {
    std::size_t length = 0;
    string(length);
  }
  // A sequence of elements of @p elementSize bytes whose first field has @p align bytes.
  void skipSequence(std::size_t elementSize, std::size_t align) {
    const uint32_t n = read<uint32_t>();
    // An empty sequence has no padding: alignment comes with an element.
    if (n == 0 || !reserve(align, 0)) return;
    if (n > (size_ - at_) / elementSize) {
      ok_ = false;
      return;
    }
    at_ += static_cast<std::size_t>(n) * elementSize;
  }

 private:
  // Aligns for a value of @p align bytes and checks that @p bytes follow.
  bool reserve(std::size_t align, std::size_t bytes) {
    const std::size_t aligned = (at_ + align - 1) / align * align;
    if (!ok_ || aligned > size_ || bytes > size_ - aligned) {
      ok_ = false;
      return false;
    }
    at_ = aligned;
    return true;
  }

  const unsigned char* data_;
  std::size_t size_;
  std::size_t at_ = 0;
  bool ok_ = true;
};

bool littleEndian() {
  const uint16_t one = 1;
  unsigned char first = 0;
  std::memcpy(&first, &one, 1);
  return first == 1;
}

// The fields of a std_msgs/Header (the stamp and the frame id).
void readHeader(CdrReader& in, int32_t& sec, uint32_t& nanosec, const char*& frameId, std::size_t& size) {
  sec = in.read<int32_t>();
  nanosec = in.read<uint32_t>();
  frameId = in.string(size);
}

}  // namespace

std::vector<BodyFrame> framesFromMarkers(const visualization_msgs_msg_dds__MarkerArray_& message,
                                         std::vector<std::string>& problems, const BodyFilter& wanted) {
  MarkerFrames frames(problems, wanted);
  const auto& markers = message.markers_;
  for (uint32_t i = 0; i < markers._length; ++i) {
    const visualization_msgs_msg_dds__Marker_& m = markers._buffer[i];
    const char* frameId = text(m.header_.frame_id_);
    const MarkerHead head{
        i, m.id_, m.action_, m.header_.stamp_.sec_, m.header_.stamp_.nanosec_, frameId, std::strlen(frameId)};
    const AzureKinectJoint* joint = nullptr;
    skeleton::Skeleton* frame = frames.target(head, joint);
    const auto& p = m.pose_.position_;
    if (frame != nullptr) frames.set(head, *joint, *frame, p.x_, p.y_, p.z_);
  }
  return frames.take();
}

bool framesFromMarkersCdr(const unsigned char* data, std::size_t size, std::vector<BodyFrame>& frames,
                          std::vector<std::string>& problems, const BodyFilter& wanted) {
  // The encapsulation identifier, two bytes big-endian: 0x0001 plain CDR
  // little-endian, 0x0000 big-endian (what ROS 2 sends on Fast DDS and
  // Cyclone DDS alike). Read in place in this machine's order only; XCDR2
  // and the other byte order are left to Cyclone DDS's deserializer.
  if (data == nullptr || size < 4 || data[0] != 0 || data[1] != (littleEndian() ? 1 : 0)) return false;
  CdrReader in(data + 4, size - 4);
  std::vector<std::string> found;
  MarkerFrames out(found, wanted);
  const uint32_t count = in.read<uint32_t>();
  for (uint32_t i = 0; i < count && in.ok(); ++i) {
    MarkerHead head{i, 0, 0, 0, 0, nullptr, 0};
    readHeader(in, head.sec, head.nanosec, head.frameId, head.frameIdSize);
    in.skipString();  // ns
    head.id = in.read<int32_t>();
    in.read<int32_t>();  // type
    head.action = in.read<int32_t>();
    const double x = in.read<double>(), y = in.read<double>(), z = in.read<double>();
    in.skip(8, 4);           // the orientation
    in.skip(8, 3);           // scale
    in.skip(4, 4);           // color
    in.skip(4, 2);           // lifetime
    in.skip(1);              // frame_locked
    in.skipSequence(24, 8);  // points (geometry_msgs/Point)
    in.skipSequence(16, 4);  // colors (std_msgs/ColorRGBA)
    in.skipString();         // texture_resource
    int32_t sec = 0;
    uint32_t nanosec = 0;
    const char* ignored = nullptr;
    std::size_t ignoredSize = 0;
    readHeader(in, sec, nanosec, ignored, ignoredSize);  // texture: its header,
    in.skipString();                                     // format
    in.skipSequence(1, 1);                               // and data
    in.skipSequence(8, 4);                               // uv_coordinates (two floats)
    in.skipString();                                     // text
    in.skipString();                                     // mesh_resource
    in.skipString();                                     // mesh_file: filename
    in.skipSequence(1, 1);                               // and data
    in.skip(1);                                          // mesh_use_embedded_materials
    if (!in.ok()) break;
    const AzureKinectJoint* joint = nullptr;
    skeleton::Skeleton* frame = out.target(head, joint);
    if (frame != nullptr) out.set(head, *joint, *frame, x, y, z);
  }
  if (!in.ok()) return false;
  std::vector<BodyFrame> made = out.take();
  frames.insert(frames.end(), std::make_move_iterator(made.begin()), std::make_move_iterator(made.end()));
  problems.insert(problems.end(), std::make_move_iterator(found.begin()),
                  std::make_move_iterator(found.end()));
  return true;
}

std::vector<BodyFrame> framesFromSkeleton(const hammer_msgs_msg_dds__Skeleton_& message,
                                          std::vector<std::string>& problems, const BodyFilter& wanted) {
  const std::string body = text(message.body_id_);
  const std::string where = "hammer_msgs/Skeleton of body \"" + body + "\"";
  const uint32_t n = message.joint_names_._length;
  if (message.positions_._length != n || message.tracked_._length != n) {
    problems.push_back(where + ": " + std::to_string(n) + " joint names, " +
                       std::to_string(message.positions_._length) + " positions and " +
                       std::to_string(message.tracked_._length) + " tracked flags; message skipped");
    return {};
  }
  if (body.empty()) {
    problems.push_back(where + ": empty body id; message skipped");
    return {};
  }
  if (wanted && !wanted(body)) return {};
  BodyFrame f;
  f.body = body;
  f.frameId = text(message.header_.frame_id_);
  if (!secondsOf(message.header_.stamp_.sec_, message.header_.stamp_.nanosec_, f.frame.time)) {
    problems.push_back(where + ": header stamp nanosec " + std::to_string(message.header_.stamp_.nanosec_) +
                       " is not below 10^9; message skipped");
    return {};
  }
  for (uint32_t i = 0; i < n; ++i) {
    const char* name = text(message.joint_names_._buffer[i]);
    Joint joint;
    if (!skeleton::jointFromName(name, joint)) {
      problems.push_back(where + ": unknown joint name \"" + std::string(name) + "\" ignored");
      continue;
    }
    if (!message.tracked_._buffer[i]) continue;
    const auto& p = message.positions_._buffer[i];
    const skeleton::Vector3 position(p.x_, p.y_, p.z_);
    if (!usablePosition(p.x_, p.y_, p.z_)) {
      problems.push_back(where + " " + name + ": " + positionProblem(position) + "; joint left untracked");
      continue;
    }
    f.frame.set(joint, position);
  }
  std::vector<BodyFrame> frames;
  frames.push_back(std::move(f));
  return frames;
}

}  // namespace ros2
}  // namespace HAMMER
