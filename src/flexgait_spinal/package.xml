<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>flexgait_spinal</name>
  <version>0.1.0</version>
  <description>The flexgait spinal cord: stretch reflexes, stance reflex modules, conduction delays, and the spinal_cord node.</description>
  <maintainer email="maintainers@flexgait.org">flexgait maintainers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>rclpy</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>flexgait_msgs</exec_depend>
  <exec_depend>flexgait_common</exec_depend>
  <exec_depend>flexgait_sim</exec_depend>
  <!-- Python packages from PyPI, pinned in ros2_ws/requirements.lock (no rosdep keys for all of them) -->
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-yaml</exec_depend>

  <test_depend>python3-pytest</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
