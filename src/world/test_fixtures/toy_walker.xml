<!-- A toy planar robot for the registry test: a torso on three planar root joints (x, z,
     pitch) and a two-hinge leg. Observation qpos[1:] + qvel: 4 + 5 = 9; 2 actuators. -->
<mujoco model="toy_walker">
  <compiler angle="degree" inertiafromgeom="true"/>
  <option timestep="0.002" integrator="RK4"/>
  <default>
    <joint armature="1" damping="1" limited="true"/>
    <geom condim="1" contype="1" conaffinity="0" friction="0.9 0.1 0.1" density="1000"/>
    <motor ctrllimited="true" ctrlrange="-1 1" gear="100"/>
  </default>
  <worldbody>
    <geom name="floor" type="plane" size="20 20 0.1" condim="3" conaffinity="1"/>
    <body name="torso">
      <joint name="rootx" type="slide" axis="1 0 0" limited="false" armature="0" damping="0"/>
      <joint name="rootz" type="slide" axis="0 0 1" ref="1.0" limited="false" armature="0"
             damping="0"/>
      <joint name="rooty" type="hinge" axis="0 1 0" pos="0 0 1.0" limited="false" armature="0"
             damping="0"/>
      <geom name="torso_geom" type="capsule" fromto="0 0 1.2 0 0 0.8" size="0.05"/>
      <body name="thigh">
        <joint name="hip" type="hinge" axis="0 -1 0" pos="0 0 0.8" range="-120 0"/>
        <geom type="capsule" fromto="0 0 0.8 0 0 0.45" size="0.05"/>
        <body name="shin">
          <joint name="knee" type="hinge" axis="0 -1 0" pos="0 0 0.45" range="-120 0"/>
          <geom type="capsule" fromto="0 0 0.45 0 0 0.1" size="0.04"/>
        </body>
      </body>
    </body>
  </worldbody>
  <actuator>
    <motor name="hip_motor" joint="hip"/>
    <motor name="knee_motor" joint="knee"/>
  </actuator>
</mujoco>
