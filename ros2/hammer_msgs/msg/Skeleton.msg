# One frame of one tracked body, for trackers that publish nothing standard.
# Positions are metres in HAMMER's skeleton frame (Kinect v1 skeleton space:
# y up, z away from the sensor, x to the sensor's left); left and right are
# the person's own.

std_msgs/Header header
string body_id
# Joint names as HAMMER spells them: head, shoulder_center (or neck), spine
# (or torso), hip_center, left_shoulder, left_elbow, left_wrist, left_hand,
# right_shoulder, ..., right_foot. joint_names, positions and tracked have
# the same length.
string[] joint_names
geometry_msgs/Point[] positions
# false: the tracker lost the joint; its position is ignored.
bool[] tracked
