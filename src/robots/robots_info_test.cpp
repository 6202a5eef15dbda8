// The MuJoCo-free robot registry: the four built-in robots, their layouts and the errors.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "robots/robot_info.h"
#include "util/error.h"

namespace prec::robots {
namespace {

std::string errorOf(void (*fn)()) {
  try {
    fn();
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

TEST(RobotsInfo, FourRobotsInThePapersOrder) {
  EXPECT_EQ(robotNames(), (std::vector<std::string>{"hopper", "walker2d", "halfcheetah", "ant"}));
  EXPECT_EQ(robotNameList(","), "hopper,walker2d,halfcheetah,ant");
}

TEST(RobotsInfo, DimsAndFamilies) {
  struct Want {
    const char* name;
    int obs, act;
    bool free_base;
    DescriptorFamily family;
  };
  for (const Want& w : {Want{"hopper", 11, 3, false, DescriptorFamily::kGait},
                        Want{"walker2d", 17, 6, false, DescriptorFamily::kGait},
                        Want{"halfcheetah", 17, 6, false, DescriptorFamily::kHeading},
                        Want{"ant", 27, 8, true, DescriptorFamily::kHeading}}) {
    const RobotInfo& r = robotInfo(w.name);
    EXPECT_EQ(r.name, w.name);
    EXPECT_EQ(r.obs_dim, w.obs) << w.name;
    EXPECT_EQ(r.act_dim, w.act) << w.name;
    EXPECT_EQ(r.free_base, w.free_base) << w.name;
    EXPECT_EQ(r.descriptor_family, w.family) << w.name;
    EXPECT_EQ(r.range(kJointVelocities).size, w.act) << w.name;  // one motor per joint
  }
  EXPECT_EQ(robotInfo("ant").dataset_obs_dims, std::vector<int>{111});
  EXPECT_TRUE(robotInfo("hopper").dataset_obs_dims.empty());
}

// The named ranges cover every observation entry exactly once, in order.
TEST(RobotsInfo, RangesTileTheObservation) {
  for (const std::string& name : robotNames()) {
    const RobotInfo& r = robotInfo(name);
    std::vector<IndexRange> ranges;
    for (const auto& entry : r.obs_ranges) ranges.push_back(entry.second);
    std::sort(ranges.begin(), ranges.end(),
              [](const IndexRange& a, const IndexRange& b) { return a.start < b.start; });
    int next = 0;
    for (const IndexRange& range : ranges) {
      EXPECT_EQ(range.start, next) << name;
      next = range.start + range.size;
    }
    EXPECT_EQ(next, r.obs_dim) << name;
  }
}

TEST(RobotsInfo, NamedIndicesOfTheLayouts) {
  // Planar: qpos[1:] = z, pitch, joints; qvel = vx, vz, pitch rate, joint rates.
  const RobotInfo& hopper = robotInfo("hopper");
  EXPECT_EQ(hopper.range(kTorsoPitch).start, 1);
  EXPECT_EQ(hopper.range(kRootVelocity).start, 5);
  EXPECT_EQ(hopper.range(kPitchRate).start, 7);
  EXPECT_EQ(hopper.range(kJointVelocities).start, 8);
  EXPECT_EQ(robotInfo("walker2d").range(kRootVelocity).start, 8);
  // Ant: qpos[2:] = z, quaternion, 8 joints; qvel = v (3), angular velocity (3), 8 joint rates.
  const RobotInfo& ant = robotInfo("ant");
  EXPECT_EQ(ant.range(kTorsoOrientation).start, 1);
  EXPECT_EQ(ant.range(kTorsoOrientation).size, 4);
  EXPECT_EQ(ant.range(kRootVelocity).start, 13);
  EXPECT_EQ(ant.range(kAngularVelocity).start, 16);
  EXPECT_EQ(ant.range(kJointVelocities).start, 19);
}

TEST(RobotsInfo, D4rlScoreUsesTheReferenceReturns) {
  EXPECT_NEAR(d4rlScore("hopper", -20.272305), 0.0, 1e-9);
  EXPECT_NEAR(d4rlScore("walker2d", 4592.3), 100.0, 1e-9);
  EXPECT_NEAR(d4rlScore("halfcheetah", -280.178953), 0.0, 1e-9);
  EXPECT_NEAR(d4rlScore("ant", (-325.6 + 3879.7) / 2), 50.0, 1e-9);
}

TEST(RobotsInfo, UnknownNamesGetTheOneError) {
  EXPECT_FALSE(isRobot("humanoid"));
  EXPECT_EQ(errorOf([] { robotInfo("humanoid"); }),
            "env: value 'humanoid' is not one of hopper, walker2d, halfcheetah, ant");
  EXPECT_EQ(errorOf([] { d4rlScore("humanoid", 0); }), unknownRobot("humanoid").what());
  EXPECT_EQ(errorOf([] { robotInfo("hopper").range("tail"); }),
            "robot 'hopper': observation range 'tail' is not defined");
}

TEST(RobotsInfo, RegistrationValidatesAndListsByOrder) {
  EXPECT_EQ(errorOf([] { registerRobotInfo(robotInfo("hopper")); }),
            "robot 'hopper': registered twice");
  EXPECT_EQ(errorOf([] {
              RobotInfo bad = planarRobotInfo("bad", 2);
              bad.d4rl_expert = 1;
              bad.obs_ranges[kTorsoZ] = {8, 2};
              registerRobotInfo(bad);
            }),
            "robot 'bad': range 'torso_z' [8, 10) is not inside [0, 9)");
  EXPECT_EQ(errorOf([] { registerRobotInfo(planarRobotInfo("flat", 2)); }),
            "robot 'flat': d4rl_expert 0 is not above d4rl_random 0");
  EXPECT_FALSE(isRobot("bad"));

  RobotInfo first = planarRobotInfo("aardvark", 1);
  first.order = -1;
  first.d4rl_expert = 10;
  registerRobotInfo(first);
  EXPECT_EQ(robotNames().front(), "aardvark");
  EXPECT_EQ(robotInfo("aardvark").obs_dim, 7);
  EXPECT_NE(std::string(unknownRobot("x").what()).find("aardvark"), std::string::npos);
}

}  // namespace
}  // namespace prec::robots
