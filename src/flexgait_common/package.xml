<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>flexgait_common</name>
  <version>0.1.0</version>
  <description>What the flexgait body and nervous system share: channel and signal layouts, conduction delay lines and the pathway table, the compiled-kernel helpers, plain CDR; and, apart in flexgait_common.ros, the node base class, QoS and the message codecs.</description>
  <maintainer email="maintainers@flexgait.org">flexgait maintainers</maintainer>
  <license>Apache-2.0</license>

  <!-- only flexgait_common.ros needs these; the rest of the package is plain Python and numpy -->
  <exec_depend>rclpy</exec_depend>
  <exec_depend>builtin_interfaces</exec_depend>
  <exec_depend>flexgait_msgs</exec_depend>
  <!-- Python packages from PyPI, pinned in ros2_ws/requirements.lock (no rosdep keys for all of them) -->
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-yaml</exec_depend>

  <test_depend>python3-pytest</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
