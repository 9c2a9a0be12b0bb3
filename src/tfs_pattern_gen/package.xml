<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>tfs_pattern_gen</name>
  <version>0.1.0</version>
  <description>Truncated Fourier Series joint patterns and the GAOFSF genetic algorithm.</description>
  <maintainer email="maintainers@tfs-walking.invalid">TFS walking maintainers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>mujoco_bridge</exec_depend>
  <exec_depend>rclpy</exec_depend>
  <exec_depend>trajectory_msgs</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>rcl_interfaces</exec_depend>

  <test_depend>python3-pytest</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
