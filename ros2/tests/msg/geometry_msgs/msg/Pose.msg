# geometry_msgs/msg/Pose: the fields of the definition the bridge speaks (ROS 2 Humble), comments removed.
Point position
Quaternion orientation
