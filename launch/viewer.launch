<launch>
  <!-- The robot driven by the policy server, the scripted users labelling, and rviz showing the
       robot (tf + geom markers) and the cluster map. scripts/rviz-screenshot runs it under Xvfb.
       Example: roslaunch launch/viewer.launch bundle_dir:=$PWD/runs/r1/bundle
                public_key:=$PWD/keys/prec_signing.pub env:=hopper pool:=$PWD/data/pools/hopper.h5 users:=30 -->
  <arg name="bundle_dir"/>
  <arg name="public_key"/>
  <arg name="env" default="ant" doc="the sim's robot; must be the pool's and the bundle's"/>
  <arg name="pool"/>
  <arg name="users" default="30"/>
  <arg name="labels_per_user" default="50"/>
  <arg name="db_path" default="prec_viewer_labels.db"/>
  <arg name="accepted_bundle_dir" default="policy_server/accepted_bundle"/>
  <arg name="rviz" default="true"/>
  <include file="$(dirname)/sim.launch">
    <arg name="env" value="$(arg env)"/>
    <arg name="sim_time" value="false"/>
  </include>
  <include file="$(dirname)/policy_server.launch">
    <arg name="bundle_dir" value="$(arg bundle_dir)"/>
    <arg name="public_key" value="$(arg public_key)"/>
    <arg name="pool" value="$(arg pool)"/>
    <arg name="accepted_bundle_dir" value="$(arg accepted_bundle_dir)"/>
    <arg name="observation" value="/sim/observation"/>
    <arg name="action" value="/sim/action"/>
  </include>
  <include file="$(dirname)/scripted_users.launch">
    <arg name="pool" value="$(arg pool)"/>
    <arg name="users" value="$(arg users)"/>
    <arg name="labels_per_user" value="$(arg labels_per_user)"/>
    <arg name="db_path" value="$(arg db_path)"/>
  </include>
  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz" args="-d $(dirname)/../config/prec.rviz"/>
</launch>
