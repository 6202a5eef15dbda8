// MJCF of the robot, written for this project from the body figures of the Gym/Gymnasium
// model (docs/robots.md).

namespace prec::world::models {

// Hopper: torso (3 planar root DOF) -> thigh -> leg -> foot. Density 1000 gives Gym's
// masses: torso 3.665, thigh 4.058, leg 2.781, foot 5.316 (total 15.82).
// Robot geoms collide with the floor only (contype 1, conaffinity 0).
const char* hopperXml() {
  return R"MJCF(
<mujoco model="hopper">
  <compiler angle="degree" inertiafromgeom="true"/>
  <option timestep="0.002" integrator="RK4"/>
  <default>
    <joint armature="1" damping="1" limited="true"/>
    <geom condim="1" contype="1" conaffinity="0" friction="0.9 0.1 0.1" density="1000"
          solimp=".8 .8 .01" solref=".02 1" rgba="0.8 0.6 0.4 1"/>
    <motor ctrllimited="true" ctrlrange="-1 1" gear="200"/>
  </default>
  <worldbody>
    <light directional="true" pos="0 0 3" dir="0 0 -1"/>
    <geom name="floor" type="plane" size="40 40 0.1" condim="3" conaffinity="1"
          rgba="0.8 0.9 0.8 1"/>
    <body name="torso">
      <joint name="rootx" type="slide" axis="1 0 0" limited="false" armature="0" damping="0"/>
      <joint name="rootz" type="slide" axis="0 0 1" ref="1.25" limited="false" armature="0"
             damping="0"/>
      <joint name="rooty" type="hinge" axis="0 1 0" pos="0 0 1.25" limited="false"
             armature="0" damping="0"/>
      <geom name="torso_geom" type="capsule" fromto="0 0 1.45 0 0 1.05" size="0.05"/>
      <body name="thigh">
        <joint name="thigh_joint" type="hinge" axis="0 -1 0" pos="0 0 1.05" range="-150 0"/>
        <geom name="thigh_geom" type="capsule" fromto="0 0 1.05 0 0 0.6" size="0.05"/>
        <body name="leg">
          <joint name="leg_joint" type="hinge" axis="0 -1 0" pos="0 0 0.6" range="-150 0"/>
          <geom name="leg_geom" type="capsule" fromto="0 0 0.6 0 0 0.1" size="0.04"/>
          <body name="foot">
            <joint name="foot_joint" type="hinge" axis="0 -1 0" pos="0 0 0.1" range="-45 45"/>
            <geom name="foot_geom" type="capsule" fromto="-0.13 0 0.1 0.26 0 0.1" size="0.06"
                  friction="2.0 0.1 0.1"/>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
  <actuator>
    <motor name="thigh_motor" joint="thigh_joint"/>
    <motor name="leg_motor" joint="leg_joint"/>
    <motor name="foot_motor" joint="foot_joint"/>
  </actuator>
</mujoco>
)MJCF";
}

}  // namespace prec::world::models
