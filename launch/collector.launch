<launch>
  <!-- The preference collector: labels in (topic `labels`, service `submit_labels`), durable
       SQLite store, acks on `label_acks`, latched `collector_stats`, `diagnostics`.
       Parameters and their defaults: config/collector.yaml. -->
  <arg name="segment_pool" doc="trajectory pool (HDF5) whose segment ids users label"/>
  <arg name="db_path" default="prec_labels.db" doc="SQLite label store (relative to ROS_HOME)"/>
  <arg name="env" default="" doc="expected env of the pool; empty accepts the pool's"/>
  <arg name="output" default="screen"/>
  <node pkg="prec_server" type="collector_node" name="collector" output="$(arg output)"
        required="true">
    <rosparam command="load" file="$(dirname)/../config/collector.yaml"/>
    <param name="segment_pool" value="$(arg segment_pool)"/>
    <param name="db_path" value="$(arg db_path)"/>
    <param name="env" value="$(arg env)"/>
  </node>
</launch>
