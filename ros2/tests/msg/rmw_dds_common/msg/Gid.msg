# rmw_dds_common/msg/Gid: the fields of the definition the bridge speaks (ROS 2 Humble), comments removed.
char[24] data
