// SPR pretraining on a tiny synthetic linear system (s' = s + A s + B a): the loss must fall,
// training is seeded and reproducible, the frozen encoder round-trips through its file, and
// the feature cache holds exactly the encoder's output per segment step.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <random>

#include "learning/spr.h"
#include "learning/spr_features.h"
#include "util/error.h"

namespace prec::learning {
namespace {

struct Synthetic {
  nn::Matrix s, a, next;
};

Synthetic makeData(nn::Index n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<float> normal(0.f, 1.f);
  const int obs = 5, act = 2;
  auto draw = [&](nn::Index r, nn::Index c) {
    nn::Matrix m(r, c);
    for (nn::Index i = 0; i < m.size(); ++i) m.data()[i] = normal(rng);
    return m;
  };
  const nn::Matrix A = 0.3f * draw(obs, obs), B = draw(obs, act);
  Synthetic d{3.0f * draw(obs, n), draw(act, n), {}};
  d.s.row(0).array() += 10.0f;  // an offset the normalisation must remove
  d.next = d.s + A * d.s + B * d.a;
  return d;
}

SprConfig smallConfig() {
  SprConfig c;
  c.hidden = {32, 32};
  c.latent = 16;
  c.predictor_hidden = 32;
  c.weight_decay = 1e-4;
  c.batch = 64;
  c.epochs = 6;
  c.lr = 3e-3;
  c.dropout = 0.1;
  c.seed = 7;
  return c;
}

TEST(LearningSpr, LossFallsOnALearnableSystem) {
  const Synthetic d = makeData(2000, 1);
  const SprResult r = trainSpr({d.s, d.a, d.next}, smallConfig());
  ASSERT_EQ(r.lossCurve.size(), 6u);
  // Normalised targets start near unit variance; a linear system is easy to fit.
  EXPECT_GT(r.lossCurve.front(), 0.2);
  EXPECT_LT(r.lossCurve.back(), 0.25 * r.lossCurve.front());
  EXPECT_EQ(r.encoder.latentDim(), 16);
}

TEST(LearningSpr, SeededAndReproducible) {
  const Synthetic d = makeData(500, 2);
  SprConfig c = smallConfig();
  c.epochs = 2;
  SprResult a = trainSpr({d.s, d.a, d.next}, c), b = trainSpr({d.s, d.a, d.next}, c);
  EXPECT_EQ(a.lossCurve, b.lossCurve);
  EXPECT_EQ(a.encoder.net().params(), b.encoder.net().params());
  c.seed = 8;
  SprResult other = trainSpr({d.s, d.a, d.next}, c);
  EXPECT_NE(a.encoder.net().params(), other.encoder.net().params());
}

TEST(LearningSpr, EncoderFileRoundTripAndCorruption) {
  const Synthetic d = makeData(300, 3);
  SprConfig c = smallConfig();
  c.epochs = 1;
  SprResult r = trainSpr({d.s, d.a, d.next}, c);
  const std::string path = testing::TempDir() + "prec_spr_encoder_" + std::to_string(::getpid());
  r.encoder.save(path);
  Encoder back = Encoder::load(path);
  const nn::Matrix z1 = r.encoder.encode(d.s, d.a), z2 = back.encode(d.s, d.a);
  EXPECT_EQ(z1, z2);
  EXPECT_EQ(z1, r.encoder.encode(d.s, d.a));  // evaluation mode: no dropout, deterministic
  {
    std::fstream f(path, std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(60);
    f.put('\x7f');
  }
  try {
    Encoder::load(path);
    FAIL() << "corrupt file loaded";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("checksum mismatch"), std::string::npos) << e.what();
  }
  std::remove(path.c_str());
}

TEST(LearningSpr, FeatureCacheMatchesTheEncoderPerStep) {
  const Synthetic d = makeData(400, 4);
  SprConfig c = smallConfig();
  c.epochs = 1;
  SprResult r = trainSpr({d.s, d.a, d.next}, c);
  const int T = 10;
  const std::vector<std::int64_t> starts{0, 100, 390, 37};
  const FeatureCache cache = buildFeatureCache(r.encoder, d.s, d.a, starts, T);
  ASSERT_EQ(cache.features.rows(), 16);
  ASSERT_EQ(cache.features.cols(), 4 * T);
  EXPECT_EQ(cache.bytes(), sizeof(float) * 16 * 4 * T);
  const nn::Matrix all = r.encoder.encode(d.s, d.a);
  for (int s = 0; s < 4; ++s)
    for (int t = 0; t < T; ++t)
      EXPECT_LT((cache.features.col(s * T + t) - all.col(starts[s] + t)).cwiseAbs().maxCoeff(),
                1e-5f)
          << "segment " << s << " step " << t;
  try {
    buildFeatureCache(r.encoder, d.s, d.a, {0, 395}, T);
    FAIL();
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "segment 1: start 395 + T 10 exceeds the 400 transitions");
  }
}

TEST(LearningSpr, ConfigFromPaperYamlAndBadValues) {
  const std::string dir = std::string(PREC_TEST_ROOT) + "/config/";
  const SprConfig c = sprConfigFrom(Config::load(dir + "paper.yaml").section("spr"));
  EXPECT_EQ(c.hidden, (std::vector<int>{256, 256}));
  EXPECT_EQ(c.latent, 128);
  EXPECT_EQ(c.predictor_hidden, 256);
  EXPECT_EQ(c.batch, 1024);
  EXPECT_EQ(c.epochs, 20);
  EXPECT_DOUBLE_EQ(c.lr, 3e-4);
  EXPECT_DOUBLE_EQ(c.weight_decay, 1e-4);
  EXPECT_DOUBLE_EQ(c.dropout, 0.1);
  // ci.yaml overrides two keys over paper.yaml through `base:`; the rest is inherited.
  const SprConfig ci = sprConfigFrom(Config::load(dir + "ci.yaml").section("spr"));
  EXPECT_EQ(ci.epochs, 2);
  EXPECT_EQ(ci.batch, 256);
  EXPECT_EQ(ci.hidden, (std::vector<int>{256, 256}));
  // A config with no spr: section of its own takes the whole section from its base.
  const std::string inherit = testing::TempDir() + "prec_spr_base_" + std::to_string(::getpid());
  std::ofstream(inherit) << "base: " << dir << "paper.yaml\n";
  EXPECT_EQ(sprConfigFrom(Config::load(inherit).section("spr")).epochs, 20);
  std::remove(inherit.c_str());
  // A bad value names the key; a missing key names the key and the file.
  const std::string path = testing::TempDir() + "prec_spr_bad_" + std::to_string(::getpid());
  std::ofstream(path) << "base: " << dir << "paper.yaml\nspr:\n  batch: 0\n";
  try {
    sprConfigFrom(Config::load(path).section("spr"));
    FAIL();
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "spr.batch: value 0 is not > 0");
  }
  try {
    sprConfigFrom(Config::parse("spr: {latent: 4}", "inline").section("spr"));
    FAIL();
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "config inline: spr.hidden: missing");
  }
  std::remove(path.c_str());
  const Synthetic d = makeData(10, 5);
  nn::Matrix wrong = d.next.topRows(3);
  EXPECT_THROW(SprTrainer({d.s, d.a, wrong}, smallConfig()), Error);
}

}  // namespace
}  // namespace prec::learning
