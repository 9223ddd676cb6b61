# geometry_msgs/msg/Quaternion: the fields of the definition the bridge speaks (ROS 2 Humble), comments removed.
float64 x 0
float64 y 0
float64 z 0
float64 w 1
