// The deployable Policy: it computes the actor's tanh(mu) of the normalised state from raw
// observations, act() and actBatch() agree, save/load round-trips exactly and names the file
// on errors, and act() (and IqlTrainer::step()) perform no heap allocation, counted by a
// replaced operator new.
#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <new>

#include "policy/iql.h"
#include "policy/iql_test_support.h"
#include "policy/policy.h"

namespace {
std::atomic<long> gNews{0};
}  // namespace

void* operator new(std::size_t size) {
  gNews.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(size ? size : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size) {
  gNews.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(size ? size : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept {
  std::free(p);
}
void operator delete[](void* p) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t) noexcept {
  std::free(p);
}
void operator delete[](void* p, std::size_t) noexcept {
  std::free(p);
}

namespace prec::policy {
namespace {

namespace fs = std::filesystem;

fs::path tempPath(const std::string& name) {
  return fs::path(::testing::TempDir()) / ("prec_policy_" + std::to_string(getpid()) + "_" + name);
}

// An actor and non-trivial normalisation statistics (obs 5, act 3).
struct Fixture {
  nn::Mlp actor{nn::MlpConfig{{5, 16, 16, 6}}, 21};
  nn::Vector mean = nn::Vector::LinSpaced(5, -1.0f, 2.0f);
  nn::Vector inv_std = nn::Vector::LinSpaced(5, 0.5f, 3.0f);
  nn::Matrix obs = nn::Matrix::Random(5, 9) * 3.0f;
};

TEST(Policy, ActIsTanhOfTheActorMeanOnTheNormalisedState) {
  Fixture f;
  Policy policy(f.actor, f.mean, f.inv_std);
  EXPECT_EQ(policy.obsDim(), 5);
  EXPECT_EQ(policy.actDim(), 3);
  const nn::Matrix normalised =
      ((f.obs.colwise() - f.mean).array().colwise() * f.inv_std.array()).matrix();
  const nn::Matrix expected = f.actor.forward(normalised, false).topRows(3).array().tanh().matrix();
  nn::Matrix batch(3, f.obs.cols());
  policy.actBatch(f.obs, batch);
  EXPECT_LT((batch - expected).cwiseAbs().maxCoeff(), 1e-5f);
  for (int j = 0; j < f.obs.cols(); ++j) {
    float a[3];
    policy.act(f.obs.col(j).data(), a);
    // One sample goes through GEMV, a batch through GEMM: equal up to float summation order.
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(a[i], batch(i, j), 1e-6f) << "obs " << j;
  }
}

TEST(Policy, ActAllocatesNothing) {
  Fixture f;
  Policy policy(f.actor, f.mean, f.inv_std);
  float a[3];
  policy.act(f.obs.col(0).data(), a);  // first call outside the count, like the server's warm-up
  const long before = gNews.load();
  for (int j = 0; j < f.obs.cols(); ++j) policy.act(f.obs.col(j).data(), a);
  const long after = gNews.load();
  EXPECT_EQ(after - before, 0) << "operator new calls inside act()";
  // The counter works: an allocation is seen.
  auto* probe = new std::vector<int>(10);
  EXPECT_GT(gNews.load(), after);
  delete probe;
}

TEST(IqlTrainer, StepAllocatesNothingAfterTheFirst) {
  const IqlDataset data = testing::banditDataset(500, 3, 2, 23);
  IqlConfig c = testing::paperIqlConfig();
  c.batch = 64;
  c.hidden = {32, 32};
  IqlTrainer trainer(data, c);
  trainer.step();
  const long before = gNews.load();
  trainer.runSteps(5);
  EXPECT_EQ(gNews.load() - before, 0) << "operator new calls inside IqlTrainer::step()";
}

TEST(Policy, SaveLoadRoundTripIsExactAndErrorsNameTheFile) {
  Fixture f;
  Policy policy(f.actor, f.mean, f.inv_std);
  const fs::path path = tempPath("p.bin");
  policy.save(path.string());
  Policy loaded = Policy::load(path.string());
  EXPECT_EQ(loaded.obsDim(), 5);
  EXPECT_EQ(loaded.actDim(), 3);
  nn::Matrix a(3, f.obs.cols()), b(3, f.obs.cols());
  policy.actBatch(f.obs, a);
  loaded.actBatch(f.obs, b);
  EXPECT_TRUE(a == b);

  // A file of another kind, and a damaged one.
  const fs::path other = tempPath("mlp.bin");
  f.actor.save(other.string());
  try {
    Policy::load(other.string());
    FAIL() << "an mlp file was read as a policy";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(other.string()), std::string::npos) << e.what();
  }
  std::string bytes;
  {
    std::ifstream in(path, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  bytes[bytes.size() / 2] ^= 0x40;
  std::ofstream(path, std::ios::binary) << bytes;
  try {
    Policy::load(path.string());
    FAIL() << "a corrupt policy file was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(path.string()), std::string::npos) << e.what();
  }
  fs::remove(path);
  fs::remove(other);
}

TEST(Policy, FromTrainerTakesRawObservations) {
  // States far from 0 with a small spread: the trainer's statistics are the pool's, and the
  // policy it hands out takes raw observations of that scale.
  IqlDataset data = testing::banditDataset(200, 2, 1, 22);
  data.states = (data.states.array() * 0.01f + 50.0f).matrix();
  data.next_states = data.states;
  IqlConfig c = testing::paperIqlConfig();
  c.steps = 5;
  c.batch = 32;
  c.hidden = {8};
  IqlTrainer trainer(data, c);
  trainer.runSteps(5);
  EXPECT_NEAR(trainer.stateMean()[0], 50.0f, 0.01f);
  EXPECT_GT(trainer.stateInvStd()[0], 100.0f);
  Policy policy = trainer.policy();
  float a = 0;
  policy.act(data.states.col(0).data(), &a);
  EXPECT_TRUE(std::isfinite(a));
  const nn::Matrix wrongObs = nn::Matrix::Zero(3, 2);
  nn::Matrix out(1, 2);
  EXPECT_THROW(policy.actBatch(wrongObs, out), Error);
}

}  // namespace
}  // namespace prec::policy
