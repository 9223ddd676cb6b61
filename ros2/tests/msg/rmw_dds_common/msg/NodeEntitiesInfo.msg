# rmw_dds_common/msg/NodeEntitiesInfo: the fields of the definition the bridge speaks (ROS 2 Humble), comments removed.
string<=256 node_namespace
string<=256 node_name
Gid[] reader_gid_seq
Gid[] writer_gid_seq
