# trajectory_msgs/msg/JointTrajectoryPoint: the fields of the definition the bridge speaks (ROS 2 Humble), comments removed.
float64[] positions
float64[] velocities
float64[] accelerations
float64[] effort
builtin_interfaces/Duration time_from_start
