# trajectory_msgs/msg/JointTrajectory: the fields of the definition the bridge speaks (ROS 2 Humble), comments removed.
std_msgs/Header header
string[] joint_names
JointTrajectoryPoint[] points
