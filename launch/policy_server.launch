<launch>
  <!-- The policy server: serves a signed bundle's cluster policies to the sim (observation in,
       action out), assigns users (assign_user), picks whose policy drives the sim
       (set_active_user), accepts verified bundles from policy_bundle, draws cluster_map.
       Parameters and their meaning: config/policy_server.yaml.
       Example: roslaunch launch/policy_server.launch bundle_dir:=$PWD/runs/r1/bundle
                public_key:=$PWD/keys/prec_signing.pub pool:=$PWD/data/pools/hopper.h5 -->
  <arg name="bundle_dir" default="" doc="bundle served at start-up; empty = the last accepted one"/>
  <arg name="public_key" doc="trusted signing key (prec_signing.pub)"/>
  <arg name="pool" doc="pool the users label (the bundle's training pool)"/>
  <arg name="accepted_bundle_dir" default="policy_server/accepted_bundle"/>
  <arg name="label_store" default="" doc="collector's SQLite store; empty = request labels only"/>
  <arg name="manager" default="" doc="nodelet manager to load into; empty = its own process"/>
  <arg name="observation" default="observation" doc="the sim's observation topic"/>
  <arg name="action" default="action" doc="the sim's action topic"/>
  <arg name="output" default="screen"/>
  <arg name="observation_poll" default="0.0" doc="s to busy-poll for observations before sleeping"/>
  <arg name="observation_inline" default="false"
       doc="answer observations on the thread that delivers them (config/policy_server.yaml)"/>
  <group if="$(eval manager == '')">
    <node pkg="prec_server" type="policy_server_node" name="policy_server" output="$(arg output)"
          required="true">
      <remap from="observation" to="$(arg observation)"/>
      <remap from="action" to="$(arg action)"/>
      <rosparam command="load" file="$(dirname)/../config/policy_server.yaml"/>
      <param name="bundle_dir" value="$(arg bundle_dir)"/>
      <rosparam param="public_keys" subst_value="true">[$(arg public_key)]</rosparam>
      <param name="pool" value="$(arg pool)"/>
      <param name="accepted_bundle_dir" value="$(arg accepted_bundle_dir)"/>
      <param name="label_store" value="$(arg label_store)"/>
      <param name="observation_poll" value="$(arg observation_poll)"/>
      <param name="observation_inline" value="$(arg observation_inline)"/>
    </node>
  </group>
  <group unless="$(eval manager == '')">
    <node pkg="nodelet" type="nodelet" name="policy_server" output="$(arg output)"
          args="load prec_server/PolicyServerNodelet $(arg manager)" required="true">
      <remap from="observation" to="$(arg observation)"/>
      <remap from="action" to="$(arg action)"/>
      <rosparam command="load" file="$(dirname)/../config/policy_server.yaml"/>
      <param name="bundle_dir" value="$(arg bundle_dir)"/>
      <rosparam param="public_keys" subst_value="true">[$(arg public_key)]</rosparam>
      <param name="pool" value="$(arg pool)"/>
      <param name="accepted_bundle_dir" value="$(arg accepted_bundle_dir)"/>
      <param name="label_store" value="$(arg label_store)"/>
      <param name="observation_poll" value="$(arg observation_poll)"/>
      <param name="observation_inline" value="$(arg observation_inline)"/>
    </node>
  </group>
</launch>
