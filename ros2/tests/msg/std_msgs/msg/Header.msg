# std_msgs/msg/Header: the fields of the definition the bridge speaks (ROS 2 Humble), comments removed.
builtin_interfaces/Time stamp
string frame_id
