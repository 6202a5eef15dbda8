<launch>
  <!-- Test fixture for the learner rostests: a collector on the tiny fixture pool and scripted
       users labelling into it (6 users x 6 labels, three groups, noise 0). -->
  <arg name="db_path"/>
  <include file="$(find prec_learning)/../launch/scripted_users.launch">
    <arg name="pool" value="$(find prec_learning)/../test/fixtures/tiny_pool_hopper.h5"/>
    <arg name="db_path" value="$(arg db_path)"/>
    <arg name="users" value="6"/>
    <arg name="labels_per_user" value="6"/>
  </include>
</launch>
