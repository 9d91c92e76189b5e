<?xml version="1.0"?>
<!-- Records every topic of the walker suite into one bag, beside any running suite (simulation
     or hardware), or from walker_sim.launch record:=true.
       roslaunch walker_sim record.launch [bag:=/path/run.bag]
     Then: rosbag info /path/run.bag (walker_sim.launch: rosrun walker_analysis walker_bag_report ...)
     recorder:=rosbag (the default here) is rosbag record, which keeps 100 messages per topic and
     on a loaded machine loses some of the suite's 1 kHz messages; recorder:=walker is walker_sim's
     walker_record, the same with deep queues (walker_sim.launch record:=true uses it). -->
<launch>
  <arg name="bag" default="" doc="the bag file, relative to ROS_HOME (~/.ros), .bag appended when missing; empty: walker_YYYY-MM-DD-HH-MM-SS.bag in ROS_HOME"/>
  <arg name="recorder" default="rosbag" doc="rosbag (rosbag record) or walker (walker_sim's walker_record, deep queues)"/>
  <arg name="topics" default="/joint_states /tf /tf_static /clock /diagnostics /rosout /walker/state /walker/gait_event /walker/hip_torque /walker/markers"
       doc="the topics recorded (ROS names, separated by spaces)"/>

  <!-- bag:= is checked while roslaunch reads this file, before any node starts (walker_record
       check-bag-hex mode: the directory exists and takes files, the name can be a file and fits on
       one line, no unfinished BAG.active is there). A bad one stops roslaunch with exit status 1
       and one line "walker_record: bag:=VALUE: why" (then roslaunch's own lines on the failed
       command). The path travels as bytes in hex, which no shell-like splitting changes, and
       comes back as the private parameter ~bag, absolute; rosbag record gets it shell-quoted.
       (bag_text: the value with a prefix, which $(eval) leaves a string, even for bag:=0001.) -->
  <arg name="bag_text" value="bag:=$(arg bag)"/>
  <arg name="bag_hex" value="$(eval 'x' + bag_text[5:].encode('utf-8', 'surrogateescape').hex())"/>
  <arg name="bag_quoted" value="$(eval &quot;'&quot; + bag_text[5:].replace(&quot;'&quot;, &quot;'\\''&quot;) + &quot;'&quot;)"/>
  <!-- topics:= must be ROS names (roslaunch splits a node's arguments like a shell: a quote in
       one would stop the launch with nodes already started); else one line, exit status 1. -->
  <arg name="bad_topics" value="$(eval ' '.join(t for t in str(topics).split() if not t.isascii() or not t.replace('/', 'a').replace('_', 'a').replace('~', 'a').isalnum() or t[0].isdigit()))"/>
  <group if="$(eval str(bad_topics) != '' and (m for m in ()).throw(ValueError(
      'topics:=' + str(topics) + ' holds ' + str(bad_topics) + ', not a ROS topic name (letters, digits, _ and /)')))"/>

  <param name="walker_record/bag" type="str" command="$(find walker_sim)/walker_record --check-bag-hex $(arg bag_hex)"/>
  <node name="walker_record" pkg="$(eval 'walker_sim' if recorder == 'walker' else 'rosbag')"
        type="$(eval 'walker_record' if recorder == 'walker' else 'record')" output="screen"
        args="$(eval (('--output-name=' + bag_quoted) if bag_text != 'bag:=' else '-o walker') + ' --tcpnodelay ' + str(topics) if recorder == 'rosbag' else str(topics))"/>
</launch>
