# hri_msgs/msg/IdsList: the fields of the definition the bridge speaks (ROS 2 Humble), comments removed.
Header header
string[] ids
