<launch>
  <!-- The whole node suite on a committed pool (Ant by default; config/quick.yaml is sized for it): the MuJoCo sim, scripted users labelling
       into the collector (SQLite store in results/demo), the learner (config/quick.yaml) and the
       policy server, which accepts the learner's signed bundle and drives the sim; rviz with
       rviz:=true. scripts/demo (make demo) starts it, sends the Learn goal and walks the users.
       Example: roslaunch launch/demo.launch rviz:=true -->
  <arg name="env" default="ant" doc="the sim's robot; must be the pool's"/>
  <arg name="pool" default="$(dirname)/../data/pools/$(arg env).h5"/>
  <arg name="out" default="$(dirname)/../results/demo" doc="store, runs, keys, accepted bundle"/>
  <arg name="keys_dir" default="$(arg out)/keys" doc="prec keys generate output (signs and verifies)"/>
  <arg name="config" default="$(dirname)/../config/quick.yaml"/>
  <arg name="dist" default="three_groups"/>
  <arg name="users" default="30"/>
  <arg name="labels_per_user" default="50"/>
  <arg name="noise" default="0"/>
  <arg name="seed" default="0"/>
  <arg name="policy_server" default="true" doc="false: label and learn only"/>
  <arg name="rviz" default="false"/>
  <include file="$(dirname)/sim.launch">
    <arg name="env" value="$(arg env)"/>
    <arg name="sim_time" value="false"/>
  </include>
  <include file="$(dirname)/scripted_users.launch">
    <arg name="pool" value="$(arg pool)"/>
    <arg name="db_path" value="$(arg out)/labels.db"/>
    <arg name="dist" value="$(arg dist)"/>
    <arg name="users" value="$(arg users)"/>
    <arg name="labels_per_user" value="$(arg labels_per_user)"/>
    <arg name="noise" value="$(arg noise)"/>
    <arg name="seed" value="$(arg seed)"/>
  </include>
  <include file="$(dirname)/learner.launch">
    <arg name="runs_dir" value="$(arg out)/runs"/>
    <arg name="config" value="$(arg config)"/>
    <arg name="config_yaml" value="{deploy: {signing_key: $(arg keys_dir)/prec_signing.key, public_keys: [$(arg keys_dir)/prec_signing.pub]}}"/>
    <arg name="pool" value="$(arg pool)"/>
    <arg name="labels_db" value="$(arg out)/labels.db"/>
  </include>
  <include if="$(arg policy_server)" file="$(dirname)/policy_server.launch">
    <arg name="public_key" value="$(arg keys_dir)/prec_signing.pub"/>
    <arg name="pool" value="$(arg pool)"/>
    <arg name="accepted_bundle_dir" value="$(arg out)/accepted_bundle"/>
    <arg name="label_store" value="$(arg out)/labels.db"/>
    <arg name="observation" value="/sim/observation"/>
    <arg name="action" value="/sim/action"/>
  </include>
  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz" args="-d $(dirname)/../config/prec.rviz"/>
</launch>
