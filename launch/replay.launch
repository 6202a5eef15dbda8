<launch>
  <!-- Replays a rosbag of PreferenceLabel messages (topic /labels) into the collector, then, once
       the collector has seen every label of the bag, sends a Learn goal to the learner.
       Example: roslaunch launch/replay.launch bag:=$PWD/test/fixtures/labels.bag
                  segment_pool:=$PWD/test/fixtures/tiny_pool_hopper.h5 db_path:=/tmp/labels.db
                  env:=hopper k:=2 config:=$PWD/config/ci.yaml
                  config_yaml:="{deploy: {signing_key: $PWD/results/demo/keys/prec_signing.key,
                                public_keys: [$PWD/results/demo/keys/prec_signing.pub]}}"
       learn:=false only replays (the collector alone). -->
  <arg name="bag" doc="bag file with prec_msgs/PreferenceLabel on /labels"/>
  <arg name="segment_pool"/>
  <arg name="db_path" default="prec_labels.db"/>
  <arg name="env" default=""/>
  <arg name="delay" default="2" doc="seconds rosbag waits after advertising, so the collector subscribes first"/>
  <arg name="learn" default="true" doc="start the learner and send a goal after the replay"/>
  <arg name="k" default="3" doc="clusters of the Learn goal"/>
  <arg name="config" default="$(dirname)/../config/quick.yaml"/>
  <arg name="config_yaml" default="" doc="inline overrides of the run config (the signing key)"/>
  <arg name="runs_dir" default="$(dirname)/../results/runs"/>
  <arg name="run_id" default="" doc="'' = a new run; an existing id resumes it"/>
  <include file="$(dirname)/collector.launch">
    <arg name="segment_pool" value="$(arg segment_pool)"/>
    <arg name="db_path" value="$(arg db_path)"/>
    <arg name="env" value="$(arg env)"/>
  </include>
  <node pkg="rosbag" type="play" name="label_replay" args="--quiet -d $(arg delay) $(arg bag)"
        required="false"/>
  <group if="$(arg learn)">
    <include file="$(dirname)/learner.launch">
      <arg name="runs_dir" value="$(arg runs_dir)"/>
      <arg name="config" value="$(arg config)"/>
      <arg name="config_yaml" value="$(arg config_yaml)"/>
      <arg name="pool" value="$(arg segment_pool)"/>
      <arg name="labels_db" value="$(arg db_path)"/>
    </include>
    <node pkg="prec_learning" type="learn_goal.py" name="learn_goal" output="screen"
          args="--wait-bag $(arg bag) --k $(arg k) --env '$(arg env)' --run-id '$(arg run_id)'"/>
  </group>
</launch>
