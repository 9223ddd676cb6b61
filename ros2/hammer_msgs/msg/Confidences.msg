# The confidence of every inverse-forward model pair of one body, published
# on /hammer/confidences with each decision. header.stamp is the timestamp
# of the skeleton frame the values belong to.

std_msgs/Header header
string body_id
# pair_names[i] has confidence values[i].
string[] pair_names
float64[] values
