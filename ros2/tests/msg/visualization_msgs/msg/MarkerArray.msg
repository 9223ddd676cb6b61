# visualization_msgs/msg/MarkerArray: the fields of the definition the bridge speaks (ROS 2 Humble), comments removed.
Marker[] markers
