<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>flexgait_sim</name>
  <version>0.1.0</version>
  <description>The flexgait plant: a 14-DoF MuJoCo body with 22 Hill-type muscle-tendon units, its sensors, and the plant node.</description>
  <maintainer email="maintainers@flexgait.org">flexgait maintainers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>rclpy</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>visualization_msgs</exec_depend>
  <exec_depend>rosgraph_msgs</exec_depend>
  <exec_depend>flexgait_msgs</exec_depend>
  <exec_depend>flexgait_common</exec_depend>
  <!-- Python packages from PyPI, pinned in ros2_ws/requirements.lock (no rosdep keys for all of them) -->
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-yaml</exec_depend>

  <test_depend>python3-pytest</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
