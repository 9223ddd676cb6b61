# std_msgs/msg/ColorRGBA: the fields of the definition the bridge speaks (ROS 2 Humble), comments removed.
float32 r
float32 g
float32 b
float32 a
