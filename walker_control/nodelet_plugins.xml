<library path="lib/libwalker_control_nodelet">
  <class name="walker_control/ControllerNodelet" type="walker_control::ControllerNodelet"
         base_class_type="nodelet::Nodelet">
    <description>
      The self-excitation hip controller T2 = -k*theta3 of Ono, Takahashi and Shimada: phase and
      swing leg from the knee angles, theta3 from eq. (10) or ground truth, HipTorque answers to
      each JointState.
    </description>
  </class>
</library>
