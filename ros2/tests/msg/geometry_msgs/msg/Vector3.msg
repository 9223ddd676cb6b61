# geometry_msgs/msg/Vector3: the fields of the definition the bridge speaks (ROS 2 Humble), comments removed.
float64 x
float64 y
float64 z
