<library path="lib/libwalker_control_nodelet">
  <class name="walker_control/ControllerNodelet" type="walker_control::ControllerNodelet"
         base_class_type="nodelet::Nodelet">
    <description>
      The self-excitation hip controller T2 = -k*theta3 of Ono, Takahashi and Shimada: phase and
      swing leg from the knee angles, theta3 from eq. (10) or ground truth, HipTorque answers to
      each JointState.
    </description>
  </class>
  <class name="walker_control/GaitEstimatorNodelet" type="walker_control::GaitEstimatorNodelet"
         base_class_type="nodelet::Nodelet">
    <description>
      The gait from the encoders: heel strikes (located by the fit walker_analysis fit --bag
      uses) and knee strikes on walker/gait_event, the eq.-(10) state on walker/estimated_state.
    </description>
  </class>
</library>
