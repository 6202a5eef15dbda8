# A control command for the sim node, in the env's control range.
std_msgs/Header header
float32[] data
