<launch>
  <!-- Scripted users streaming labels into the collector (both on one pool).
       Example: roslaunch launch/scripted_users.launch pool:=$PWD/data/pools/hopper.h5 \
                  users:=30 labels_per_user:=50 noise:=1 db_path:=/tmp/labels.db
       Parameters and defaults: config/scripted_users.yaml; docs/users.md. -->
  <arg name="pool" doc="trajectory pool (HDF5); also the collector's segment_pool"/>
  <arg name="db_path" default="prec_labels.db"/>
  <arg name="dist" default="three_groups"/>
  <arg name="users" default="30"/>
  <arg name="labels_per_user" default="50"/>
  <arg name="noise" default="0"/>
  <arg name="seed" default="0"/>
  <arg name="rate" default="0.0" doc="labels/s; 0 = as fast as acks allow"/>
  <arg name="with_collector" default="true"/>
  <include if="$(arg with_collector)" file="$(dirname)/collector.launch">
    <arg name="segment_pool" value="$(arg pool)"/>
    <arg name="db_path" value="$(arg db_path)"/>
  </include>
  <node pkg="prec_sim" type="scripted_users_node" name="scripted_users" output="screen">
    <rosparam command="load" file="$(dirname)/../config/scripted_users.yaml"/>
    <param name="config_dir" value="$(dirname)/../config"/>
    <param name="pool" value="$(arg pool)"/>
    <param name="dist" value="$(arg dist)"/>
    <param name="users" value="$(arg users)"/>
    <param name="labels_per_user" value="$(arg labels_per_user)"/>
    <param name="noise" value="$(arg noise)"/>
    <param name="seed" value="$(arg seed)"/>
    <param name="rate" value="$(arg rate)"/>
  </node>
</launch>
