#pragma once

/** @file
 * Body-tracking messages → HAMMER skeleton frames.
 *
 * Two inputs:
 * - `visualization_msgs/MarkerArray` as the Azure Kinect ROS driver
 *   publishes it on `/body_tracking_data`: one SPHERE marker per joint of
 *   every tracked body, `id = body_id * 100 + joint_index` (the joint index
 *   of the Azure Kinect Body Tracking SDK, `k4abt_joint_id_t`, 0..31), the
 *   position in metres in the depth camera's frame (x right, y down, z away
 *   from the camera, as the sensor sees it);
 * - `hammer_msgs/Skeleton`: joint names as skeleton::jointName() spells them,
 *   positions already in HAMMER's frame.
 *
 * HAMMER's frame is the Kinect v1 skeleton space (y up, z away from the
 * sensor, x to the sensor's left: docs/recording_format.md), so an Azure
 * Kinect position (x, y, z) becomes (-x, -y, z): a half turn about the
 * optical axis, which keeps every angle and every left and right.
 *
 * Whatever a message holds, the conversion never throws on its content: a
 * joint it cannot use (non-finite or out-of-range position, unknown joint
 * id or name, duplicate) is left untracked and described in the problems
 * list, and the rest of the message is used.
 *
 * Thread safety: free functions on their arguments only.
 */

#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <map>
#include <mutex>
#include <string>
#include <vector>

#include <hammer/skeleton/skeleton.hpp>

#include <dds/dds.h>

// The generated C types, declared only: HAMMER's headers never include
// generated ones, so that a program may also include another DDS
// implementation's types of the same names (the Fast DDS test peer does).
struct visualization_msgs_msg_dds__MarkerArray_;
struct hammer_msgs_msg_dds__Skeleton_;

namespace HAMMER {
namespace ros2 {

/** Number of joints of the Azure Kinect Body Tracking SDK (K4ABT_JOINT_COUNT). */
constexpr int kAzureKinectJointCount = 32;

/** Azure Kinect marker ids: body_id * kMarkerIdsPerBody + joint index. */
constexpr int kMarkerIdsPerBody = 100;

/** A coordinate farther than this from the sensor (metres) is out of range. */
constexpr double kMaxCoordinate = 100.0;

/** One joint of the Azure Kinect Body Tracking SDK and where HAMMER puts it. */
struct AzureKinectJoint {
  const char* name;       ///< the SDK's name, e.g. "ELBOW_LEFT"
  bool mapped;            ///< false: HAMMER has no such joint, the marker is ignored
  skeleton::Joint joint;  ///< the HAMMER joint when mapped
};

/** The 32 Azure Kinect joints by index (the table of docs/ros2.md). */
const std::array<AzureKinectJoint, kAzureKinectJointCount>& azureKinectJoints();

/** The frame of one body in one message. */
struct BodyFrame {
  std::string body;          ///< body id as the message names it ("3", "bdy_a1")
  std::string frameId;       ///< header.frame_id of the message
  skeleton::Skeleton frame;  ///< time = header stamp in seconds
};

/**
 * Which bodies a conversion makes frames of (by the id the message gives,
 * "3", "bdy_a1"); asked once per body and message, before any of the
 * body's joints is read. Empty: every body.
 */
using BodyFilter = std::function<bool(const std::string& body)>;

/**
 * The bodies of one MarkerArray, in order of first appearance. Markers
 * with an action other than ADD are ignored; a body's time is the stamp of
 * its first marker. A body @p wanted refuses is skipped whole, its
 * problems unreported (its joints, its stamp).
 * @param problems receives one line per joint or marker that was not used
 */
std::vector<BodyFrame> framesFromMarkers(const visualization_msgs_msg_dds__MarkerArray_& message,
                                         std::vector<std::string>& problems,
                                         const BodyFilter& wanted = BodyFilter());

/**
 * framesFromMarkers() on the serialized MarkerArray as DDS delivers it:
 * the CDR encapsulation header, then plain CDR (XCDR1, ROS 2's encoding)
 * in this machine's byte order. Only each marker's stamp, frame id, id,
 * action and position are read, in place: the other fields are skipped
 * over, no string is copied, and a body @p wanted refuses costs no more
 * than walking its markers. Same frames, same problems.
 * @return false, with @p frames and @p problems untouched, if @p data is
 *   in another encoding or does not hold a whole MarkerArray (then
 *   deserialize it and use framesFromMarkers())
 */
bool framesFromMarkersCdr(const unsigned char* data, std::size_t size, std::vector<BodyFrame>& frames,
                          std::vector<std::string>& problems, const BodyFilter& wanted = BodyFilter());

/**
 * The one body of a hammer_msgs/Skeleton; no frame if the message is
 * unusable as a whole (sequences of different lengths, bad stamp) or its
 * body is one @p wanted refuses.
 */
std::vector<BodyFrame> framesFromSkeleton(const hammer_msgs_msg_dds__Skeleton_& message,
                                          std::vector<std::string>& problems,
                                          const BodyFilter& wanted = BodyFilter());

/**
 * Body ids of ROS messages (strings) ↔ HAMMER body ids (integers). A
 * decimal id ("3") is that integer; any other string ("bdy_a1") gets one
 * from 2^40 up, the same for as long as the bridge runs.
 * Thread safety: every function may be called from any thread.
 */
class BodyIds {
 public:
  std::int64_t toHammer(const std::string& name);
  /** The name @p id was made from; its decimal form if none. */
  std::string toRos(std::int64_t id) const;

 private:
  mutable std::mutex mutex_;
  std::map<std::string, std::int64_t> ids_;
  std::map<std::int64_t, std::string> names_;
  std::int64_t next_ = std::int64_t(1) << 40;
};

/** The DDS type visualization_msgs::msg::dds_::MarkerArray_. */
const dds_topic_descriptor_t& markerArrayType();
/** The DDS type hammer_msgs::msg::dds_::Skeleton_. */
const dds_topic_descriptor_t& skeletonType();

/** Seconds of a ROS time; false if nanosec is not below 10^9. */
bool secondsOf(int32_t sec, uint32_t nanosec, double& seconds);

}  // namespace ros2
}  // namespace HAMMER
