<?xml version="1.0"?>
<!-- The simulated walker: walker_control common.launch (robot_description,
     robot_state_publisher, walker_control) plus the simulation node walker_sim, which stands
     where the hardware driver stands in the robot's launch.
       roslaunch walker_sim walker_sim.launch                     # uniform model, k = 6, real time
       roslaunch walker_sim walker_sim.launch mode:=lockstep duration:=60 record:=true
       roslaunch walker_sim walker_sim.launch nodelets:=true      # sim and controller in one process -->
<launch>
  <arg name="model" default="uniform" doc="uniform (Table 1, the paper's analytical model) or robot (Table 2)"/>
  <arg name="k" default="6.0" doc="self-excitation gain, N m/rad (the uniform model walks for about 4.8 to 7)"/>
  <arg name="mode" default="realtime"
       doc="realtime: paced to the wall clock, commands held for command_timeout; lockstep: /clock, one command per state, as fast as the loop allows"/>
  <arg name="rviz" default="$(eval optenv('DISPLAY', '') != '')" doc="start rviz (default: when $DISPLAY is set)"/>
  <arg name="record" default="false" doc="record every suite topic (record.launch)"/>
  <arg name="bag" default="" doc="the bag file for record:=true, relative to ROS_HOME, .bag appended when missing (record.launch checks it before anything starts); empty: walker_DATE.bag in ROS_HOME"/>
  <arg name="duration" default="0" doc="shut down after this many seconds of simulated time (0: run until stopped)"/>
  <arg name="theta3_source" default="ground_truth"
       doc="ground_truth (walker/state; the default: at k = 6 the uniform model walks with it) or estimate (eq. 10 from the joint angles, as the robot must: at k = 6 it scuffs after two steps, at k = 5.5 it walks)"/>
  <arg name="nodelets" default="false" doc="run the simulator and the controller as nodelets in one manager"/>
  <arg name="step_length" default="0.22" doc="the start's step length, m (0.22: in the k = 6 gait's basin)"/>
  <arg name="slope_deg" default="0.0" doc="floor slope, deg (> 0 descends in the walking direction)"/>
  <arg name="auto_reset" default="false" doc="after a fall, start again by itself"/>
  <arg name="manager" default="walker_manager" doc="the nodelet manager's name (nodelets:=true)"/>
  <arg name="controller" default="true" doc="start walker_control"/>
  <arg name="controller_required" default="true" doc="the launch ends when the controller ends (false: tests that kill it)"/>
  <arg name="rsp" default="true" doc="start robot_state_publisher (false: only the simulator and the controller, e.g. for benchmarks)"/>
  <arg name="busy_poll" default="0"
       doc="lockstep: seconds the simulator polls for the controller's answer before sleeping (e.g. 0.0005: faster, costs a core while it polls)"/>
  <arg name="max_speed" default="$(eval 1.0 if record else 0.0)"
       doc="lockstep: at most this many simulated seconds per wall second (0: as fast as the loop allows; recording: 1, so that rosbag keeps every message)"/>
  <arg name="rt_priority" default="0"
       doc="if > 0: run the simulator and the controller (or their nodelet manager) with SCHED_FIFO at this priority (chrt; needs the right to), for low real-time latency on a busy machine; never with busy_poll"/>
  <arg name="clock_period" default="0" doc="lockstep: simulated seconds between /clock messages (0: every control period)"/>

  <arg name="sim_time" default="$(eval mode == 'lockstep')"
       doc="set /use_sim_time (lockstep: the simulator's /clock); false for several simulators at once"/>
  <arg name="start_subscribers" default="$(eval 1 + (1 if record else 0) + (1 if rsp else 0))"
       doc="lockstep: /joint_states subscribers (controller, recorder, ...) to wait for before the first state"/>
  <param name="use_sim_time" value="$(arg sim_time)"/>

  <!-- The manager first: roslaunch stops nodes in reverse order, so the nodelets leave it
       before it goes. -->
  <arg name="rt_prefix" value="$(eval ('chrt -f ' + str(rt_priority)) if float(rt_priority) > 0 else '')"/>
  <node if="$(arg nodelets)" name="$(arg manager)" pkg="nodelet" type="nodelet" args="manager"
        output="screen" required="true" launch-prefix="$(arg rt_prefix)">
    <param name="num_worker_threads" value="2"/>
  </node>

  <include file="$(find walker_control)/launch/common.launch">
    <arg name="model" value="$(arg model)"/>
    <arg name="k" value="$(arg k)"/>
    <arg name="theta3_source" value="$(arg theta3_source)"/>
    <arg name="manager" value="$(eval manager if nodelets else '')"/>
    <arg name="rsp" value="$(arg rsp)"/>
    <arg name="controller" value="$(arg controller)"/>
    <arg name="controller_required" value="$(arg controller_required)"/>
    <arg name="controller_prefix" value="$(arg rt_prefix)"/>
    <!-- /joint_states come from the simulator's node (the manager's, as nodelets) only. -->
    <arg name="state_source" value="$(eval manager if nodelets else 'walker_sim')"/>
    <!-- The simulated encoders are exact: the phase estimator needs almost no margin. -->
    <arg name="knee_free_above" value="0.001"/>
    <arg name="knee_locked_below" value="0.00025"/>
  </include>

  <rosparam ns="walker_sim" command="load" file="$(find walker_sim)/config/sim.yaml"/>
  <param name="walker_sim/mode" value="$(arg mode)"/>
  <param name="walker_sim/reference_k" value="$(arg k)"/>
  <param name="walker_sim/duration" value="$(arg duration)"/>
  <param name="walker_sim/initial_step_length" value="$(arg step_length)"/>
  <param name="walker_sim/slope_deg" value="$(arg slope_deg)"/>
  <param name="walker_sim/auto_reset" value="$(arg auto_reset)"/>
  <param name="walker_sim/clock_period" value="$(arg clock_period)"/>
  <param name="walker_sim/busy_poll" value="$(arg busy_poll)"/>
  <param name="walker_sim/max_speed" value="$(arg max_speed)"/>
  <!-- lockstep starts once the controller (and the recorder) listen to /joint_states -->
  <param name="walker_sim/start_subscribers" value="$(arg start_subscribers)"/>
  <node unless="$(arg nodelets)" name="walker_sim" pkg="walker_sim" type="walker_sim_node"
        output="screen" required="true" launch-prefix="$(arg rt_prefix)"/>
  <node if="$(arg nodelets)" name="walker_sim" pkg="nodelet" type="nodelet"
        args="load walker_sim/SimNodelet $(arg manager) --no-bond" output="screen" required="true"/>

  <include if="$(arg record)" file="$(find walker_sim)/launch/record.launch">
    <arg name="bag" value="$(arg bag)"/>
    <arg name="recorder" value="walker"/>
  </include>

  <arg name="rviz_config" default="$(find walker_description)/rviz/walker_gait.rviz"
       doc="the gait view (the robot's too: walker_driver's hardware.launch rviz:=true): fixed frame odom, the robot, TF, the markers, a camera that follows the hip"/>
  <node if="$(arg rviz)" name="walker_rviz" pkg="rviz" type="rviz" args="-d $(arg rviz_config)"/>
</launch>
