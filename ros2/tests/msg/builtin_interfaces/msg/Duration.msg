# builtin_interfaces/msg/Duration: the fields of the definition the bridge speaks (ROS 2 Humble), comments removed.
int32 sec
uint32 nanosec
