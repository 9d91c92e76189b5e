<?xml version="1.0"?>
<!-- Look at the walker and move its joints:
       roslaunch walker_description display.launch [model:=robot|uniform] [gui:=true|false]
     robot_description (load.launch) + joint_state_publisher(_gui) + robot_state_publisher + rviz.
     The fixed frame of this viewer is base_link (the hip axis). -->
<launch>
  <arg name="model" default="robot" doc="robot (Table 2, walker.urdf) or uniform (Table 1, walker_uniform.urdf)"/>
  <arg name="gui" default="$(eval optenv('DISPLAY', '') != '')"
       doc="true: joint_state_publisher_gui sliders (needs a display); false: joint_state_publisher without a window"/>
  <arg name="rviz" default="true" doc="start rviz"/>
  <arg name="rviz_config" default="$(find walker_description)/rviz/walker.rviz" doc="rviz configuration file"/>
  <arg name="load_description" default="true"
       doc="false: do not set robot_description (use the one already on the parameter server)"/>
  <!-- Start in a mid-swing posture (inner leg behind, its knee bent) so every leg is visible. -->
  <arg name="initial_positions" default="{hip: 0.35, inner_knee: 0.6, outer_knee: 0.0}"
       doc="the joint state publisher's starting joint angles (rad)"/>

  <include if="$(arg load_description)" file="$(find walker_description)/launch/load.launch">
    <arg name="model" value="$(arg model)"/>
  </include>

  <!-- joint_state_gui: joint_state_publisher_gui with a fix for Debian 12 (see the script). -->
  <node if="$(arg gui)" name="joint_state_publisher_gui" pkg="walker_description" type="joint_state_gui">
    <rosparam param="zeros" subst_value="true">$(arg initial_positions)</rosparam>
  </node>
  <node unless="$(arg gui)" name="joint_state_publisher" pkg="joint_state_publisher" type="joint_state_publisher">
    <rosparam param="zeros" subst_value="true">$(arg initial_positions)</rosparam>
  </node>
  <node name="robot_state_publisher" pkg="robot_state_publisher" type="robot_state_publisher"/>
  <node if="$(arg rviz)" name="rviz" pkg="rviz" type="rviz" args="-d $(arg rviz_config)" required="true"/>
</launch>
