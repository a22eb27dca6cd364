# darknet_ros_msgs, vendored (README.md): the messages only, generated through genmsg like
# upstream's package (which also has an action this project does not use).
cmake_minimum_required(VERSION 3.16)
project(darknet_ros_msgs)

find_package(catkin REQUIRED COMPONENTS message_generation std_msgs)

add_message_files(DIRECTORY msg FILES BoundingBox.msg BoundingBoxes.msg ObjectCount.msg)
generate_messages(DEPENDENCIES std_msgs)

catkin_package(CATKIN_DEPENDS message_runtime std_msgs)
