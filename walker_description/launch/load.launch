<?xml version="1.0"?>
<!-- Sets robot_description and nothing else (like ur_description's load_*.launch).
     model:=robot    urdf/walker.urdf, Table 2 after improvement (the built robot)
     model:=uniform  urdf/walker_uniform.urdf, Table 1 uniform bars (the analytical model) -->
<launch>
  <arg name="model" default="robot" doc="robot (Table 2, walker.urdf) or uniform (Table 1, walker_uniform.urdf)"/>
  <!-- An unknown model names a file that does not exist, so roslaunch stops and says why. -->
  <arg name="urdf_file"
       default="$(eval find('walker_description') + '/urdf/' + {'robot': 'walker.urdf', 'uniform': 'walker_uniform.urdf'}.get(model, 'unknown_model_' + model + '_use_robot_or_uniform.urdf'))"
       doc="the URDF to load; overrides model"/>
  <param name="robot_description" textfile="$(arg urdf_file)"/>
</launch>
