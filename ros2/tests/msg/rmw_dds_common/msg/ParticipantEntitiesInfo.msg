# rmw_dds_common/msg/ParticipantEntitiesInfo: the fields of the definition the bridge speaks (ROS 2 Humble), comments removed.
Gid gid
NodeEntitiesInfo[] node_entities_info_seq
