#pragma once
// The robot registry's MuJoCo-free half: what every module may know about a robot without
// simulating it (users/ computes descriptors from observations, data/ checks imported
// datasets). Each robot defines its RobotInfo in src/world/robots/<name>/<name>_info.cpp; the
// build lists those folders, so adding a robot needs no edit here. world/robot_registry.h
// adds the simulation half under the same name. docs/robots.md describes the four robots.
#include <map>
#include <string>
#include <vector>

#include "util/error.h"

namespace prec::robots {

// Observation slice [start, start + size).
struct IndexRange {
  int start = 0;
  int size = 0;
};

// Names of the observation slices the core reads.
inline constexpr const char* kTorsoZ = "torso_z";
inline constexpr const char* kTorsoPitch = "torso_pitch";              // planar robots
inline constexpr const char* kTorsoOrientation = "torso_orientation";  // free base: w, x, y, z
inline constexpr const char* kJointAngles = "joint_angles";
inline constexpr const char* kRootVelocity = "root_velocity";        // vx first; then vz or vy, vz
inline constexpr const char* kPitchRate = "pitch_rate";              // planar robots
inline constexpr const char* kAngularVelocity = "angular_velocity";  // free base: body x, y, z
inline constexpr const char* kJointVelocities = "joint_velocities";

// Which three descriptors users/descriptors computes (docs/users.md has the formulas).
enum class DescriptorFamily {
  kGait,     // energy efficiency, postural stability, gait regularity (hopper, walker2d)
  kHeading,  // postural stability, directional consistency, target-speed tracking
};

struct RobotInfo {
  std::string name;
  int order = 0;  // position in robotNames(); ties go by name
  int obs_dim = 0;
  int act_dim = 0;
  // Wider observations that datasets carry, whose first obs_dim entries follow this layout
  // (ant: D4RL's 111, which appends contact forces).
  std::vector<int> dataset_obs_dims;
  std::map<std::string, IndexRange> obs_ranges;
  // Free joint root (qpos x, y, z, quaternion) rather than a planar one (qpos x, z, pitch).
  bool free_base = false;
  // D4RL's reference returns: 0 and 100 on its normalised score.
  double d4rl_random = 0;
  double d4rl_expert = 0;
  DescriptorFamily descriptor_family = DescriptorFamily::kGait;

  // The named slice; throws prec::Error naming the robot and the range when it has none.
  const IndexRange& range(const std::string& key) const;
  // Throws prec::Error naming the robot and the field: empty name, non-positive dims, a range
  // outside [0, obs_dim), a dataset width below obs_dim, or d4rl_expert <= d4rl_random.
  void validate() const;
};

// The layout the planar robots share: qpos[1:] then qvel, that is torso z, pitch, the joint
// angles, (vx, vz), the pitch rate and the joint rates: obs_dim 5 + 2 joints.
RobotInfo planarRobotInfo(const std::string& name, int joints);

// The registered robot; throws unknownRobot(name) when there is none.
const RobotInfo& robotInfo(const std::string& name);
bool isRobot(const std::string& name);
// Every registered robot's name, by order.
std::vector<std::string> robotNames();
// The names joined by sep: "hopper, walker2d, halfcheetah, ant".
std::string robotNameList(const std::string& sep = ", ");
// The one error for an unknown robot: "env: value 'x' is not one of hopper, ...".
Error unknownRobot(const std::string& name);

// Adds a robot at run time (a test's toy robot, a plug-in); validates it and throws when the
// name is taken. The built-in robots are registered on first use of the registry.
void registerRobotInfo(RobotInfo info);

// D4RL-normalised score 100 (ret - random) / (expert - random) with the robot's references.
double d4rlScore(const std::string& robot, double ret);

}  // namespace prec::robots
