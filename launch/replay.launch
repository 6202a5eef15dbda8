<launch>
  <!-- Replays a rosbag of PreferenceLabel messages (topic /labels) into the collector.
       Example: roslaunch launch/replay.launch bag:=$PWD/test/fixtures/labels.bag
                segment_pool:=$PWD/test/fixtures/tiny_pool_hopper.h5 db_path:=/tmp/labels.db -->
  <arg name="bag" doc="bag file with prec_msgs/PreferenceLabel on /labels"/>
  <arg name="segment_pool"/>
  <arg name="db_path" default="prec_labels.db"/>
  <arg name="env" default=""/>
  <arg name="delay" default="2" doc="seconds rosbag waits after advertising, so the collector subscribes first"/>
  <include file="$(dirname)/collector.launch">
    <arg name="segment_pool" value="$(arg segment_pool)"/>
    <arg name="db_path" value="$(arg db_path)"/>
    <arg name="env" value="$(arg env)"/>
  </include>
  <node pkg="rosbag" type="play" name="label_replay" args="--quiet -d $(arg delay) $(arg bag)"
        required="false"/>
</launch>
