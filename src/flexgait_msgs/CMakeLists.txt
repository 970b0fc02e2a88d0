cmake_minimum_required(VERSION 3.8)
project(flexgait_msgs)

find_package(ament_cmake REQUIRED)
find_package(rosidl_default_generators REQUIRED)
find_package(std_msgs REQUIRED)

rosidl_generate_interfaces(${PROJECT_NAME}
  "msg/ControlParameters.msg"
  "msg/GaitCommand.msg"
  "msg/GaitCommandStatus.msg"
  "msg/ActiveGait.msg"
  "msg/GaitSwitch.msg"
  "msg/AfferentSignals.msg"
  "msg/MuscleStimulation.msg"
  "msg/DescendingCommand.msg"
  "msg/GaitEvent.msg"
  "msg/GaitMetrics.msg"
  "msg/Heartbeat.msg"
  "msg/BodyState.msg"
  DEPENDENCIES std_msgs
)

ament_export_dependencies(rosidl_default_runtime)
ament_package()
