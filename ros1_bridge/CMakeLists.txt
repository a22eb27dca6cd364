# ROS 1 bridge for the Toyota HSR (issue: ROS bridge). The only directory with ROS headers.
