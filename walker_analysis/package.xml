<?xml version="1.0"?>
<package format="3">
  <name>walker_analysis</name>
  <version>0.1.0</version>
  <description>
    The gait analysis of the self-excited kneed biped, on walker_sim's ROS-free core and gait
    library: the walker_analysis tool (the paper's studies: limit cycles, sweeps, bifurcation,
    basins, Section 2's swing leg; `fit`, Ceres, on targets or a recorded bag, in
    walker_analysis_fit), the ROS-free libraries walker_analysis_studies and
    walker_analysis_fitting, walker_section5_core (Section 5 on the core alone), the scripts
    walker_bag_report (a bag's gait metrics and plots) and walker_plots (the paper's figures), and
    their tests and benchmarks.
  </description>
  <maintainer email="walker@example.org">walker developers</maintainer>
  <license>BSD</license>

  <buildtool_depend>catkin</buildtool_depend>

  <!-- build + exec, not <depend>: the exported libraries (the studies, the fit) use no ROS, so
       nothing of these is exported to users of this package. -->
  <build_depend>walker_sim</build_depend>
  <build_depend>walker_control</build_depend>
  <build_depend>walker_msgs</build_depend>
  <build_depend>walker_ros_utils</build_depend>
  <build_depend>rosbag</build_depend>
  <build_depend>sensor_msgs</build_depend>
  <build_depend>eigen</build_depend>
  <!-- writing and reading JSON (report.cpp), the option parser (cli.cpp); header-only -->
  <build_depend>nlohmann-json-dev</build_depend>
  <build_depend>cli11</build_depend>
  <!-- fit: the least-squares stage -->
  <depend>libceres-dev</depend>
  <exec_depend>walker_sim</exec_depend>
  <exec_depend>walker_control</exec_depend>
  <exec_depend>walker_msgs</exec_depend>
  <exec_depend>walker_ros_utils</exec_depend>
  <exec_depend>rosbag</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <!-- the URDFs are read by walker_analysis, walker_section5_core, walker_plots and
       walker_bag_report (matplotlib, numpy) -->
  <exec_depend>walker_description</exec_depend>
  <exec_depend>python3-matplotlib</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <test_depend>rosunit</test_depend>
  <test_depend>rostest</test_depend>
  <test_depend>walker_emulator</test_depend>
  <test_depend>rospy</test_depend>
  <!-- bag_record: the simulator's /diagnostics -->
  <test_depend>diagnostic_msgs</test_depend>
</package>
