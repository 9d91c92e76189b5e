<library path="lib/libwalker_sim_nodelet">
  <class name="walker_sim/SimNodelet" type="walker_sim::SimNodelet" base_class_type="nodelet::Nodelet">
    <description>
      The walker simulation (realtime or lockstep): the hybrid-dynamics core behind
      /joint_states, /tf, walker/state, walker/gait_event, walker/markers and walker/hip_torque.
    </description>
  </class>
</library>
