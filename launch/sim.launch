<launch>
  <!-- The MuJoCo sim node: `roslaunch launch/sim.launch env:=walker2d rtf:=0`.
       Parameters and their defaults: config/sim.yaml; reference: docs/world.md. -->
  <arg name="env" default="hopper"/>
  <arg name="rtf" default="1.0"/>
  <arg name="sim_time" default="true"/>
  <arg name="ns" default="sim"/>
  <param name="/use_sim_time" value="$(arg sim_time)"/>
  <group ns="$(arg ns)">
    <node pkg="prec_sim" type="sim_node" name="sim_node" output="screen" required="true">
      <rosparam command="load" file="$(dirname)/../config/sim.yaml"/>
      <param name="env" value="$(arg env)"/>
      <param name="real_time_factor" value="$(arg rtf)"/>
    </node>
  </group>
</launch>
