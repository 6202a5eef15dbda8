<launch>
  <!-- The learner: actionlib server `learn` (prec_msgs/Learn); publishes latched
       `policy_bundle` and `cluster_assignment` after a validated run. Parameters and their
       defaults: config/learner.yaml. Send a goal with learn_goal.py (see its usage line):
         rosrun prec_learning learn_goal.py (k 3, env hopper) -->
  <arg name="runs_dir" default="$(dirname)/../results/runs" doc="run directories: RUNS_DIR/RUN_ID"/>
  <arg name="config" default="$(dirname)/../config/quick.yaml" doc="run config for goals that name none"/>
  <arg name="config_yaml" default="" doc="inline overrides for goals that give none (e.g. the signing key)"/>
  <arg name="pool" default="" doc="trajectory pool for goals that name none"/>
  <arg name="labels_db" default="" doc="the collector's store for goals that name none"/>
  <arg name="output" default="screen"/>
  <node pkg="prec_learning" type="learner_node" name="learner" output="$(arg output)">
    <rosparam command="load" file="$(dirname)/../config/learner.yaml"/>
    <param name="runs_dir" value="$(arg runs_dir)"/>
    <param name="config" value="$(arg config)"/>
    <param name="config_yaml" type="str" value="$(arg config_yaml)"/>
    <param name="pool" value="$(arg pool)"/>
    <param name="labels_db" value="$(arg labels_db)"/>
  </node>
</launch>
