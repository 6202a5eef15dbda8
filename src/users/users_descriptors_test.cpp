#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "users/descriptors.h"
#include "users/users_test_support.h"
#include "util/error.h"

namespace prec::users {
namespace {

using testing::HopperSegment;
using testing::unitParams;

TEST(UsersDescriptors, WeightsAreNormalisedAndMyopicFavoursTheEnd) {
  const auto u = uniformWeights(50);
  double sum = 0;
  for (double x : u) sum += x;
  EXPECT_NEAR(sum, 1.0, 1e-12);
  const auto m = myopicWeights(50, 0.9);
  sum = 0;
  for (double x : m) sum += x;
  EXPECT_NEAR(sum, 1.0, 1e-12);
  EXPECT_NEAR(m[48] / m[49], 0.9, 1e-12);  // u_t / u_{t+1} = lambda
  EXPECT_NEAR(m[0] / m[49], std::pow(0.9, 49), 1e-12);
  EXPECT_THROW(myopicWeights(50, 1.5), Error);
}

// Hand computation: energy |0.5 * 2| = 1 -> 1/2; posture 0.25 -> 1/1.25 = 0.8;
// alternating joint rates +-2: diffs^2 = 16, variance 4, gait raw 16 / 8 = 2 -> 1/3.
TEST(UsersDescriptors, HopperHandComputedSegment) {
  const HopperSegment seg(0.25, 0.5, 2.0);
  const DescriptorConfig p = unitParams("hopper");
  const Eigen::Vector3d raw = rawDescriptors(p, seg.view(), uniformWeights(50));
  EXPECT_NEAR(raw[0], 1.0, 1e-6);
  EXPECT_NEAR(raw[1], 0.25, 1e-6);
  EXPECT_NEAR(raw[2], 2.0, 1e-6);
  const Eigen::Vector3d phi = describe(p, seg.view());
  EXPECT_NEAR(phi[0], 0.5, 1e-6);
  EXPECT_NEAR(phi[1], 0.8, 1e-6);
  EXPECT_NEAR(phi[2], 1.0 / 3.0, 1e-6);
}

TEST(UsersDescriptors, PitchRateCountsWithTimeConstant) {
  HopperSegment seg(0.0, 0.5, 2.0);
  for (int t = 0; t < seg.length; ++t) seg.obs[t * 11 + 7] = 3.0f;  // pitch rate 3 rad/s
  const DescriptorConfig p = unitParams("hopper");
  EXPECT_NEAR(rawDescriptors(p, seg.view(), uniformWeights(50))[1], 0.1 * 3.0, 1e-6);
}

TEST(UsersDescriptors, SmoothJointMotionIsMoreRegularThanJitter) {
  HopperSegment smooth(0.0, 0.5, 2.0);
  for (int t = 0; t < smooth.length; ++t)
    for (int j = 0; j < 3; ++j)
      smooth.obs[t * 11 + 8 + j] = static_cast<float>(2.0 * std::sin(2 * M_PI * t / 40.0));
  const DescriptorConfig p = unitParams("hopper");
  const Eigen::Vector3d phi_smooth = describe(p, smooth.view());
  const Eigen::Vector3d phi_jitter = describe(p, HopperSegment(0.0, 0.5, 2.0).view());
  EXPECT_GT(phi_smooth[2], 0.9);
  EXPECT_GT(phi_smooth[2], phi_jitter[2]);
}

TEST(UsersDescriptors, MoreEffortIsLessEfficient) {
  const DescriptorConfig p = unitParams("hopper");
  EXPECT_GT(describe(p, HopperSegment(0.0, 0.1, 2.0).view())[0],
            describe(p, HopperSegment(0.0, 0.9, 2.0).view())[0]);
}

// Myopic weights: a segment that tilts only in its second half looks worse to a myopic user.
TEST(UsersDescriptors, MyopicWeightsEmphasiseTheEnd) {
  HopperSegment seg(0.0, 0.5, 2.0);
  for (int t = 25; t < 50; ++t) seg.obs[t * 11 + 1] = 0.4f;
  const DescriptorConfig p = unitParams("hopper");
  const double uniform = rawDescriptors(p, seg.view(), uniformWeights(50))[1];
  const double myopic = rawDescriptors(p, seg.view(), myopicWeights(50, 0.85))[1];
  EXPECT_NEAR(uniform, std::sqrt(0.5 * 0.4f * 0.4f), 1e-6);
  EXPECT_GT(myopic, uniform);
}

// Cheetah: constant forward motion is fully consistent; back-and-forth is not. Speed at the
// target tracks perfectly.
TEST(UsersDescriptors, CheetahDirectionAndSpeed) {
  DescriptorConfig p = unitParams("halfcheetah");
  p.target_speed = 2.0;
  const int T = 50, D = 17;
  std::vector<float> obs(T * D, 0.0f), act(T * 6, 0.0f);
  for (int t = 0; t < T; ++t) obs[t * D + 8] = 2.0f;  // vx
  SegmentView v{obs.data(), act.data(), T, D, 6};
  Eigen::Vector3d raw = rawDescriptors(p, v, uniformWeights(T));
  EXPECT_NEAR(raw[1], 0.0, 1e-9);
  EXPECT_NEAR(raw[2], 0.0, 1e-9);
  for (int t = 0; t < T; ++t) obs[t * D + 8] = t % 2 ? -2.0f : 2.0f;
  raw = rawDescriptors(p, v, uniformWeights(T));
  EXPECT_NEAR(raw[1], 1.0, 1e-9);                    // resultant 0
  EXPECT_NEAR(raw[2], std::sqrt(0.5 * 16.0), 1e-6);  // half the steps 4 m/s off
}

// Ant: tilt from the quaternion. A rotation of 0.3 rad about x: w = cos .15, x = sin .15.
TEST(UsersDescriptors, AntTiltFromQuaternion) {
  const DescriptorConfig p = [] {
    DescriptorConfig q = unitParams("ant");
    q.target_speed = 1.0;
    return q;
  }();
  const int T = 50, D = 27;
  std::vector<float> obs(T * D, 0.0f), act(T * 8, 0.0f);
  for (int t = 0; t < T; ++t) {
    obs[t * D + 1] = std::cos(0.15f);
    obs[t * D + 2] = std::sin(0.15f);
    obs[t * D + 13] = 1.0f;
  }
  const Eigen::Vector3d raw =
      rawDescriptors(p, {obs.data(), act.data(), T, D, 8}, uniformWeights(T));
  EXPECT_NEAR(raw[0], 0.3, 1e-5);
  EXPECT_NEAR(raw[1], 0.0, 1e-9);
  EXPECT_NEAR(raw[2], 0.0, 1e-6);
}

TEST(UsersDescriptors, AlwaysInUnitCubeOnWildSegments) {
  std::mt19937_64 rng(3);
  std::normal_distribution<float> big(0.0f, 30.0f);
  for (const char* env : {"hopper", "walker2d", "halfcheetah", "ant"}) {
    DescriptorConfig p = unitParams(env);
    p.eps = 1e-3;
    p.target_speed = 1.0;
    const int D = std::string(env) == "hopper" ? 11 : std::string(env) == "ant" ? 27 : 17;
    const int A = std::string(env) == "hopper" ? 3 : std::string(env) == "ant" ? 8 : 6;
    for (int rep = 0; rep < 20; ++rep) {
      std::vector<float> obs(50 * D), act(50 * A);
      for (auto& x : obs) x = big(rng);
      for (auto& x : act) x = big(rng) / 30.0f;
      const Eigen::Vector3d phi = describe(p, {obs.data(), act.data(), 50, D, A});
      for (int c = 0; c < 3; ++c) {
        EXPECT_GE(phi[c], 0.0) << env;
        EXPECT_LE(phi[c], 1.0) << env;
      }
    }
  }
}

TEST(UsersDescriptors, WrongDimsNameTheField) {
  const HopperSegment seg(0.0, 0.5, 2.0);
  SegmentView v = seg.view();
  v.act_dim = 4;
  try {
    describe(unitParams("hopper"), v);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("act_dim 4"), std::string::npos) << e.what();
  }
  EXPECT_THROW(rawDescriptors(unitParams("hopper"), seg.view(), uniformWeights(49)), Error);
  EXPECT_THROW(describe(unitParams("humanoid"), seg.view()), Error);
}

TEST(UsersDescriptors, RepositoryConfigLoadsForEveryEnv) {
  const DescriptorsConfig repo =
      descriptorsConfigFrom(testing::repoConfig("descriptors.yaml").section("descriptors"));
  for (const char* env : {"hopper", "walker2d", "halfcheetah", "ant"}) {
    const DescriptorConfig p = descriptorConfig(repo, env);
    EXPECT_EQ(p.env, env);
    for (const auto& s : p.squash) EXPECT_GT(s.scale, 0);
  }
  EXPECT_THROW(descriptorConfig(repo, "humanoid"), Error);
  // A key no loader reads is an error naming it (a typo cannot fall back silently).
  const Config typo = Config::parse(
      "descriptors: {eps: 0.001, hopper: {rate_tau: 0.03, energy: {center: 0, scale: 1},"
      " posture: {center: 0, scale: 1}, gait: {center: 0, scale: 1}, gaitt: 1}}",
      "inline");
  try {
    descriptorsConfigFrom(typo.section("descriptors"));
    FAIL();
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "config inline: unknown key descriptors.hopper.gaitt (a typo?)");
  }
}

TEST(UsersDescriptors, PlanarPitchIsWrapped) {
  const DescriptorConfig p = unitParams("hopper");
  const HopperSegment turned(0.25 + 2 * M_PI, 0.5, 2.0);  // a full turn over is upright again
  EXPECT_NEAR(rawDescriptors(p, turned.view(), uniformWeights(50))[1], 0.25, 1e-5);
}

}  // namespace
}  // namespace prec::users
