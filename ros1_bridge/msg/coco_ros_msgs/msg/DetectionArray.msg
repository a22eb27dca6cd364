# All detections of one camera frame (coco_ros_msgs/DetectionArray).
# header.stamp = image capture time; header.frame_id = default frame for detections whose
# pose.header.frame_id is empty.
Header header
Detection[] detections
