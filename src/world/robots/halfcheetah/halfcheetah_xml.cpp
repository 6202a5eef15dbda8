// MJCF of the robot, written for this project from the body figures of the Gym/Gymnasium
// model (docs/robots.md).

namespace prec::world::models {

// HalfCheetah: a planar torso capsule (x -0.5..0.5, radius 0.046) with a head, a back and a
// front leg of thigh, shin and foot. Joint stiffness, damping, ranges and gears are Gym's
// table; the limb layout is ours (each leg reaches 0.65 below the hip, so the feet start just
// above the floor). settotalmass rescales the densities to a total of 14.
const char* halfcheetahXml() {
  return R"MJCF(
<mujoco model="halfcheetah">
  <compiler angle="radian" inertiafromgeom="true" settotalmass="14"/>
  <option timestep="0.01" integrator="Euler"/>
  <default>
    <joint armature="0.1" limited="true" axis="0 1 0"/>
    <geom condim="3" contype="1" conaffinity="0" friction="0.4 0.1 0.1" size="0.046"
          type="capsule" rgba="0.8 0.6 0.4 1"/>
    <motor ctrllimited="true" ctrlrange="-1 1"/>
  </default>
  <worldbody>
    <light directional="true" pos="0 0 3" dir="0 0 -1"/>
    <geom name="floor" type="plane" size="40 40 0.1" conaffinity="1" rgba="0.8 0.9 0.8 1"/>
    <body name="torso" pos="0 0 0.7">
      <joint name="rootx" type="slide" axis="1 0 0" limited="false" armature="0"/>
      <joint name="rootz" type="slide" axis="0 0 1" limited="false" armature="0"/>
      <joint name="rooty" type="hinge" axis="0 1 0" limited="false" armature="0"/>
      <geom name="torso_geom" fromto="-0.5 0 0 0.5 0 0"/>
      <geom name="head_geom" fromto="0.5 0 0 0.62 0 0.16"/>
      <body name="bthigh" pos="-0.5 0 0">
        <joint name="bthigh" range="-0.52 1.05" stiffness="240" damping="6"/>
        <geom name="bthigh_geom" fromto="0 0 0 0.16 0 -0.25"/>
        <body name="bshin" pos="0.16 0 -0.25">
          <joint name="bshin" range="-0.785 0.785" stiffness="180" damping="4.5"/>
          <geom name="bshin_geom" fromto="0 0 0 -0.2 0 -0.2"/>
          <body name="bfoot" pos="-0.2 0 -0.2">
            <joint name="bfoot" range="-0.4 0.785" stiffness="120" damping="3"/>
            <geom name="bfoot_geom" fromto="0 0 0 0.05 0 -0.2"/>
          </body>
        </body>
      </body>
      <body name="fthigh" pos="0.5 0 0">
        <joint name="fthigh" range="-1 0.7" stiffness="180" damping="4.5"/>
        <geom name="fthigh_geom" fromto="0 0 0 -0.14 0 -0.24"/>
        <body name="fshin" pos="-0.14 0 -0.24">
          <joint name="fshin" range="-1.2 0.87" stiffness="120" damping="3"/>
          <geom name="fshin_geom" fromto="0 0 0 0.13 0 -0.18"/>
          <body name="ffoot" pos="0.13 0 -0.18">
            <joint name="ffoot" range="-0.5 0.5" stiffness="60" damping="1.5"/>
            <geom name="ffoot_geom" fromto="0 0 0 0.06 0 -0.23"/>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
  <actuator>
    <motor name="bthigh" joint="bthigh" gear="120"/>
    <motor name="bshin" joint="bshin" gear="90"/>
    <motor name="bfoot" joint="bfoot" gear="60"/>
    <motor name="fthigh" joint="fthigh" gear="120"/>
    <motor name="fshin" joint="fshin" gear="60"/>
    <motor name="ffoot" joint="ffoot" gear="30"/>
  </actuator>
</mujoco>
)MJCF";
}

}  // namespace prec::world::models
