#pragma once
// MuJoCo state -> ROS messages for sim_node: joint states, tf of every body, and the geoms
// as body-locked rviz markers. MuJoCo quaternions are w,x,y,z; ROS wants x,y,z,w.
#include <string>
#include <vector>

#include <geometry_msgs/TransformStamped.h>
#include <mujoco/mujoco.h>
#include <sensor_msgs/JointState.h>
#include <visualization_msgs/MarkerArray.h>

namespace prec::sim {

inline geometry_msgs::Quaternion toRos(const mjtNum* q) {
  geometry_msgs::Quaternion out;
  out.w = q[0];
  out.x = q[1];
  out.y = q[2];
  out.z = q[3];
  return out;
}

inline std::string bodyFrame(const mjModel* m, int body, const std::string& prefix,
                             const std::string& world_frame) {
  if (body == 0) return world_frame;
  const char* name = mj_id2name(m, mjOBJ_BODY, body);
  return prefix + (name ? name : "body" + std::to_string(body));
}

// Hinge and slide joints (a free joint is the root body's tf instead).
inline sensor_msgs::JointState jointStateTemplate(const mjModel* m) {
  sensor_msgs::JointState js;
  for (int j = 0; j < m->njnt; ++j) {
    if (m->jnt_type[j] != mjJNT_HINGE && m->jnt_type[j] != mjJNT_SLIDE) continue;
    const char* name = mj_id2name(m, mjOBJ_JOINT, j);
    js.name.push_back(name ? name : "joint" + std::to_string(j));
  }
  js.position.resize(js.name.size());
  js.velocity.resize(js.name.size());
  js.effort.resize(js.name.size());
  return js;
}

inline void fillJointState(const mjModel* m, const mjData* d, sensor_msgs::JointState& js) {
  size_t k = 0;
  for (int j = 0; j < m->njnt && k < js.name.size(); ++j) {
    if (m->jnt_type[j] != mjJNT_HINGE && m->jnt_type[j] != mjJNT_SLIDE) continue;
    js.position[k] = d->qpos[m->jnt_qposadr[j]];
    js.velocity[k] = d->qvel[m->jnt_dofadr[j]];
    js.effort[k] = d->qfrc_actuator[m->jnt_dofadr[j]];
    ++k;
  }
}

// world -> every body: the frame names, once (no string work per publish).
inline std::vector<geometry_msgs::TransformStamped> bodyTransformTemplate(
    const mjModel* m, const std::string& prefix, const std::string& world_frame) {
  std::vector<geometry_msgs::TransformStamped> out(m->nbody - 1);
  for (int b = 1; b < m->nbody; ++b) {
    out[b - 1].header.frame_id = world_frame;
    out[b - 1].child_frame_id = bodyFrame(m, b, prefix, world_frame);
  }
  return out;
}

// Stamps and poses of a bodyTransformTemplate, from the bodies' global poses.
inline void fillBodyTransforms(const mjData* d, const ros::Time& stamp,
                               std::vector<geometry_msgs::TransformStamped>& out) {
  for (size_t i = 0; i < out.size(); ++i) {
    const size_t b = i + 1;
    geometry_msgs::TransformStamped& t = out[i];
    t.header.stamp = stamp;
    t.transform.translation.x = d->xpos[3 * b];
    t.transform.translation.y = d->xpos[3 * b + 1];
    t.transform.translation.z = d->xpos[3 * b + 2];
    t.transform.rotation = toRos(d->xquat + 4 * b);
  }
}

// One marker per geom (a capsule is a cylinder and two spheres), placed in its body's frame
// and frame-locked, so rviz moves them with tf and the array is published once, latched.
inline visualization_msgs::MarkerArray geomMarkers(const mjModel* m, const std::string& prefix,
                                                   const std::string& world_frame) {
  constexpr double kPlaneThickness = 0.002;
  visualization_msgs::MarkerArray array;
  for (int g = 0; g < m->ngeom; ++g) {
    const mjtNum* size = m->geom_size + 3 * g;
    const mjtNum* pos = m->geom_pos + 3 * g;
    const mjtNum* quat = m->geom_quat + 4 * g;
    visualization_msgs::Marker mk;
    mk.header.frame_id = bodyFrame(m, m->geom_bodyid[g], prefix, world_frame);
    mk.ns = "geoms";
    mk.action = visualization_msgs::Marker::ADD;
    mk.frame_locked = true;
    mk.pose.position.x = pos[0];
    mk.pose.position.y = pos[1];
    mk.pose.position.z = pos[2];
    mk.pose.orientation = toRos(quat);
    mk.color.r = m->geom_rgba[4 * g];
    mk.color.g = m->geom_rgba[4 * g + 1];
    mk.color.b = m->geom_rgba[4 * g + 2];
    mk.color.a = m->geom_rgba[4 * g + 3];
    switch (m->geom_type[g]) {
      case mjGEOM_PLANE:
        mk.type = visualization_msgs::Marker::CUBE;
        mk.scale.x = 2 * size[0];
        mk.scale.y = 2 * size[1];
        mk.scale.z = kPlaneThickness;
        break;
      case mjGEOM_SPHERE:
        mk.type = visualization_msgs::Marker::SPHERE;
        mk.scale.x = mk.scale.y = mk.scale.z = 2 * size[0];
        break;
      case mjGEOM_ELLIPSOID:
        mk.type = visualization_msgs::Marker::SPHERE;
        mk.scale.x = 2 * size[0];
        mk.scale.y = 2 * size[1];
        mk.scale.z = 2 * size[2];
        break;
      case mjGEOM_BOX:
        mk.type = visualization_msgs::Marker::CUBE;
        mk.scale.x = 2 * size[0];
        mk.scale.y = 2 * size[1];
        mk.scale.z = 2 * size[2];
        break;
      case mjGEOM_CAPSULE:
      case mjGEOM_CYLINDER:
        mk.type = visualization_msgs::Marker::CYLINDER;
        mk.scale.x = mk.scale.y = 2 * size[0];
        mk.scale.z = 2 * size[1];
        break;
      default:
        continue;  // meshes and height fields: none in our robots
    }
    mk.id = static_cast<int>(array.markers.size());
    array.markers.push_back(mk);
    if (m->geom_type[g] != mjGEOM_CAPSULE) continue;
    for (double sign : {-1.0, 1.0}) {  // the capsule's end caps, along its local z
      const mjtNum axis[3] = {0, 0, sign * size[1]};
      mjtNum offset[3];
      mju_rotVecQuat(offset, axis, quat);
      visualization_msgs::Marker cap = mk;
      cap.type = visualization_msgs::Marker::SPHERE;
      cap.scale.x = cap.scale.y = cap.scale.z = 2 * size[0];
      cap.pose.position.x = pos[0] + offset[0];
      cap.pose.position.y = pos[1] + offset[1];
      cap.pose.position.z = pos[2] + offset[2];
      cap.id = static_cast<int>(array.markers.size());
      array.markers.push_back(cap);
    }
  }
  return array;
}

}  // namespace prec::sim
