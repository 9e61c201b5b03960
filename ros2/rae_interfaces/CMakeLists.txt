cmake_minimum_required(VERSION 3.8)
project(rae_interfaces)

find_package(ament_cmake REQUIRED)
find_package(rosidl_default_generators REQUIRED)
find_package(geometry_msgs REQUIRED)
find_package(action_msgs REQUIRED)

rosidl_generate_interfaces(${PROJECT_NAME}
  "msg/EStop.msg"
  "msg/Event.msg"
  "msg/ObjectSighting.msg"
  "msg/Progress.msg"
  "srv/SetPaused.srv"
  "action/Command.action"
  "action/RunTask.action"
  DEPENDENCIES geometry_msgs action_msgs
)

ament_export_dependencies(rosidl_default_runtime)
ament_package()
