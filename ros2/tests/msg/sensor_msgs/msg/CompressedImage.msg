# sensor_msgs/msg/CompressedImage: the fields of the definition the bridge speaks (ROS 2 Humble), comments removed.
std_msgs/Header header
string format
uint8[] data
