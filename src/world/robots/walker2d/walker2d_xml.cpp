// MJCF of the robot, written for this project from the body figures of the Gym/Gymnasium
// model (docs/robots.md).

namespace prec::world::models {

// Walker2d: Hopper's torso, thigh and leg, duplicated as a left leg; each foot is a capsule
// from the ankle forward 0.2 along x. Density 1000: torso 3.665, thigh 4.058, leg 2.781,
// foot 3.167 (total 23.68). The two legs share the sagittal plane, so robot geoms never
// collide with each other (contype 1, conaffinity 0), only with the floor.
const char* walker2dXml() {
  return R"MJCF(
<mujoco model="walker2d">
  <compiler angle="degree" inertiafromgeom="true"/>
  <option timestep="0.002" integrator="RK4"/>
  <default>
    <joint armature="0.01" damping="0.1" limited="true"/>
    <geom condim="3" contype="1" conaffinity="0" friction="0.7 0.1 0.1" density="1000"
          rgba="0.8 0.6 0.4 1"/>
    <motor ctrllimited="true" ctrlrange="-1 1" gear="100"/>
  </default>
  <worldbody>
    <light directional="true" pos="0 0 3" dir="0 0 -1"/>
    <geom name="floor" type="plane" size="40 40 0.1" conaffinity="1" rgba="0.8 0.9 0.8 1"/>
    <body name="torso">
      <joint name="rootx" type="slide" axis="1 0 0" limited="false" armature="0" damping="0"/>
      <joint name="rootz" type="slide" axis="0 0 1" ref="1.25" limited="false" armature="0"
             damping="0"/>
      <joint name="rooty" type="hinge" axis="0 1 0" pos="0 0 1.25" limited="false"
             armature="0" damping="0"/>
      <geom name="torso_geom" type="capsule" fromto="0 0 1.45 0 0 1.05" size="0.05"
            friction="0.9 0.1 0.1"/>
      <body name="thigh">
        <joint name="thigh_joint" type="hinge" axis="0 -1 0" pos="0 0 1.05" range="-150 0"/>
        <geom name="thigh_geom" type="capsule" fromto="0 0 1.05 0 0 0.6" size="0.05"
              friction="0.9 0.1 0.1"/>
        <body name="leg">
          <joint name="leg_joint" type="hinge" axis="0 -1 0" pos="0 0 0.6" range="-150 0"/>
          <geom name="leg_geom" type="capsule" fromto="0 0 0.6 0 0 0.1" size="0.04"
                friction="0.9 0.1 0.1"/>
          <body name="foot">
            <joint name="foot_joint" type="hinge" axis="0 -1 0" pos="0 0 0.1" range="-45 45"/>
            <geom name="foot_geom" type="capsule" fromto="0 0 0.1 0.2 0 0.1" size="0.06"
                  friction="0.9 0.1 0.1"/>
          </body>
        </body>
      </body>
      <body name="thigh_left">
        <joint name="thigh_left_joint" type="hinge" axis="0 -1 0" pos="0 0 1.05"
               range="-150 0"/>
        <geom name="thigh_left_geom" type="capsule" fromto="0 0 1.05 0 0 0.6" size="0.05"
              friction="0.9 0.1 0.1" rgba="0.7 0.3 0.6 1"/>
        <body name="leg_left">
          <joint name="leg_left_joint" type="hinge" axis="0 -1 0" pos="0 0 0.6" range="-150 0"/>
          <geom name="leg_left_geom" type="capsule" fromto="0 0 0.6 0 0 0.1" size="0.04"
                friction="0.9 0.1 0.1" rgba="0.7 0.3 0.6 1"/>
          <body name="foot_left">
            <joint name="foot_left_joint" type="hinge" axis="0 -1 0" pos="0 0 0.1"
                   range="-45 45"/>
            <geom name="foot_left_geom" type="capsule" fromto="0 0 0.1 0.2 0 0.1" size="0.06"
                  friction="1.9 0.1 0.1" rgba="0.7 0.3 0.6 1"/>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
  <actuator>
    <motor name="thigh_motor" joint="thigh_joint"/>
    <motor name="leg_motor" joint="leg_joint"/>
    <motor name="foot_motor" joint="foot_joint"/>
    <motor name="thigh_left_motor" joint="thigh_left_joint"/>
    <motor name="leg_left_motor" joint="leg_left_joint"/>
    <motor name="foot_left_motor" joint="foot_left_joint"/>
  </actuator>
</mujoco>
)MJCF";
}

}  // namespace prec::world::models
