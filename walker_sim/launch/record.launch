<?xml version="1.0"?>
<!-- Records every topic of the walker suite into one bag, beside any running suite (simulation
     or hardware), or from walker_sim.launch record:=true.
       roslaunch walker_sim record.launch [bag:=/path/run.bag]
     Then: rosrun walker_sim walker_bag_report /path/run.bag
     recorder:=rosbag (the default here) is rosbag record, which keeps 100 messages per topic and
     on a loaded machine loses some of the suite's 1 kHz messages; recorder:=walker is walker_sim's
     walker_record, the same with deep queues (walker_sim.launch record:=true uses it). -->
<launch>
  <arg name="bag" default="" doc="the bag file; empty: walker_YYYY-MM-DD-HH-MM-SS.bag in ROS_HOME (~/.ros)"/>
  <arg name="recorder" default="rosbag" doc="rosbag (rosbag record) or walker (walker_sim's walker_record, deep queues)"/>
  <arg name="topics" default="/joint_states /tf /tf_static /clock /diagnostics /rosout /walker/state /walker/gait_event /walker/hip_torque /walker/markers"
       doc="the topics recorded"/>
  <node name="walker_record" pkg="$(eval 'walker_sim' if recorder == 'walker' else 'rosbag')"
        type="$(eval 'walker_record' if recorder == 'walker' else 'record')" output="screen"
        args="$(eval ('-O ' + bag if bag else '-o walker') + (' --tcpnodelay ' if recorder == 'rosbag' else ' ') + topics)"/>
</launch>
