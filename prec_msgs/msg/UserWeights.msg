# Ground-truth preference weights of scripted users. For evaluation and rviz only:
# the learner never subscribes to this.
std_msgs/Header header
string env
string[] user_ids
float64[] weights          # N*3 row-major, each row on the 2-simplex
