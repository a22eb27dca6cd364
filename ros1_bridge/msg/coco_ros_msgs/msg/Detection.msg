# One detected object, as the perception adapter publishes it (coco_ros_msgs/Detection).
# pose.header.frame_id may be any tf frame (typically the camera optical frame); the bridge
# transforms the position into the map frame with tf2. Orientation is ignored.
string class_label     # object class, e.g. "banana" (must match the layout's object_classes)
string object_id       # instance label if the detector tracks instances, else "" (= class)
float32 confidence     # detector score [0,1]
geometry_msgs/PoseStamped pose  # object centre [m] in pose.header.frame_id
