# An object was seen (a new estimate) or moved by someone else.
uint8 SEEN=0
uint8 MOVED=1
uint8 kind
# The object's name as the domain knows it.
string object
# Where it is, in the map frame.
geometry_msgs/PoseStamped pose
# Whether the estimate is fine (close-up) or coarse (from a distance).
bool fine
