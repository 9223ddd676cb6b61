# visualization_msgs/msg/MeshFile: the fields of the definition the bridge speaks (ROS 2 Humble), comments removed.
string filename
uint8[] data
