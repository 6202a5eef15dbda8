<launch>
  <!-- The sim in lockstep (one step per action, stepping as fast as actions come) driven by
       the policy server. nodelet:=true loads both into one nodelet manager (observations and
       actions pass as shared pointers); nodelet:=false runs them as two processes (TCP).
       scripts/bench.d/serving measures its steps per second. -->
  <arg name="bundle_dir"/>
  <arg name="public_key"/>
  <arg name="pool"/>
  <arg name="accepted_bundle_dir" default="policy_server/accepted_bundle"/>
  <arg name="nodelet" default="true"/>
  <arg name="env" default="hopper"/>
  <!-- s each side busy-polls for the other's message before sleeping: 0 sleeps at once; about
       1 ms saves a thread wake-up per message (two per step) at the price of two busy cores. -->
  <arg name="poll" default="0.0"/>
  <!-- true: the server answers each observation on the thread that delivers it (the sim's
       stepping thread in one manager, roscpp's network thread between processes), so a step
       costs no thread hand-off on the server's side (config/policy_server.yaml). The default:
       it measured faster (README, "Benchmarks"); false serves them on the observation thread. -->
  <arg name="inline" default="true"/>
  <group ns="sim">
    <node if="$(arg nodelet)" pkg="nodelet" type="nodelet" name="manager" args="manager"
          output="screen" required="true"/>
    <node if="$(arg nodelet)" pkg="nodelet" type="nodelet" name="sim_node"
          args="load prec_sim/SimNodelet manager" output="screen" required="true">
      <rosparam command="load" file="$(dirname)/../config/sim.yaml"/>
      <param name="env" value="$(arg env)"/>
      <param name="real_time_factor" value="0"/>
      <param name="lockstep" value="true"/>
      <param name="lockstep_poll" value="$(arg poll)"/>
    </node>
    <node unless="$(arg nodelet)" pkg="prec_sim" type="sim_node" name="sim_node" output="screen"
          required="true">
      <rosparam command="load" file="$(dirname)/../config/sim.yaml"/>
      <param name="env" value="$(arg env)"/>
      <param name="real_time_factor" value="0"/>
      <param name="lockstep" value="true"/>
      <param name="lockstep_poll" value="$(arg poll)"/>
    </node>
    <!-- In the sim's namespace either way: a nodelet's topics and services resolve in its
         manager's namespace, so set_active_user is /sim/set_active_user in both modes. -->
    <include file="$(dirname)/policy_server.launch">
    <arg name="bundle_dir" value="$(arg bundle_dir)"/>
    <arg name="public_key" value="$(arg public_key)"/>
    <arg name="pool" value="$(arg pool)"/>
    <arg name="accepted_bundle_dir" value="$(arg accepted_bundle_dir)"/>
    <arg name="observation" value="/sim/observation"/>
    <arg name="action" value="/sim/action"/>
    <arg name="observation_poll" value="$(arg poll)"/>
    <arg name="observation_inline" value="$(arg inline)"/>
    <arg name="manager" value="$(eval '/sim/manager' if arg('nodelet') else '')"/>
    </include>
  </group>
</launch>
