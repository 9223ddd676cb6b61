# visualization_msgs/msg/UVCoordinate: the fields of the definition the bridge speaks (ROS 2 Humble), comments removed.
float32 u
float32 v
