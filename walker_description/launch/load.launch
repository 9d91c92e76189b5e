<?xml version="1.0"?>
<!-- Sets robot_description and nothing else (like ur_description's load_*.launch).
     model:=robot    urdf/walker.urdf, Table 2 after improvement (the built robot)
     model:=uniform  urdf/walker_uniform.urdf, Table 1 uniform bars (the analytical model)
     model:=identified  urdf/walker_identified.urdf, walker.urdf with the values fitted to Section
                        5.3's experiment (docs/reproduction.md; its hip rotor is the emulator's) -->
<launch>
  <arg name="model" default="robot" doc="robot (Table 2, walker.urdf), uniform (Table 1, walker_uniform.urdf) or identified (walker_identified.urdf)"/>
  <!-- Any other model is an error of one line (roslaunch prints "Value error: " and the message,
       exits 1): walker_sim.launch, common.launch, hardware.launch and display.launch pass their
       model:= here. A ValueError, not SystemExit, so that programs that load the file through
       roslaunch's Python API (rostest, roslaunch-check) get an exception. -->
  <group if="$(eval model not in ('robot', 'uniform', 'identified') and (m for m in ()).throw(ValueError(
      'model:=' + str(model) + ' is not a walker model: use model:=robot (urdf/walker.urdf, Table 2), model:=uniform (urdf/walker_uniform.urdf, Table 1) or model:=identified (urdf/walker_identified.urdf, fitted to Section 5.3)')))"/>
  <arg name="urdf_file"
       default="$(eval find('walker_description') + '/urdf/' + {'robot': 'walker.urdf', 'uniform': 'walker_uniform.urdf', 'identified': 'walker_identified.urdf'}.get(model, ''))"
       doc="the URDF to load; overrides model"/>
  <param name="robot_description" textfile="$(arg urdf_file)"/>
</launch>
