<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>tfs_learning</name>
  <version>0.1.0</version>
  <description>CMAC Q-learning agents for stride frequency and frontal balance.</description>
  <maintainer email="maintainers@tfs-walking.invalid">TFS walking maintainers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>rclpy</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>diagnostic_msgs</exec_depend>
  <exec_depend>rcl_interfaces</exec_depend>
  <exec_depend>mujoco_bridge</exec_depend>
  <exec_depend>tfs_controller</exec_depend>
  <exec_depend>tfs_pattern_gen</exec_depend>

  <test_depend>python3-pytest</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
