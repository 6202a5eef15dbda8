#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <iterator>

#include "data/h5file.h"
#include "data/pool.h"
#include "util/error.h"

namespace prec::data {
namespace {

std::string tempPath(const std::string& name) {
  return msg(::testing::TempDir(), "/prec_pool_", getpid(), "_", name);
}

// A pool of hand-made episodes with the given lengths; the last one is a timeout.
Pool makePool(const std::vector<int>& lengths) {
  Pool p;
  p.env = "hopper";
  p.obs_dim = 2;
  p.act_dim = 1;
  p.nq = 1;
  p.nv = 1;
  p.segment_length = 5;
  p.seed = 7;
  p.generator = R"({"kind":"test"})";
  p.code_version = "test";
  int t = 0;
  for (std::size_t k = 0; k < lengths.size(); ++k) {
    Episode e{static_cast<std::int64_t>(p.size()), lengths[k], static_cast<Tier>(k % 3), 0};
    for (int i = 0; i < lengths[k]; ++i, ++t) {
      p.observations.insert(p.observations.end(), {float(t), float(-t)});
      p.next_observations.insert(p.next_observations.end(), {float(t + 1), float(-t - 1)});
      p.actions.push_back(0.01f * t);
      p.rewards.push_back(0.5f);
      e.ret += 0.5;
      bool last = i + 1 == lengths[k];
      p.terminals.push_back(last && k + 1 < lengths.size());
      p.timeouts.push_back(last && k + 1 == lengths.size());
      p.qpos.push_back(t);
      p.qvel.push_back(-t);
    }
    p.episodes.push_back(e);
  }
  p.rebuildSegments();
  return p;
}

TEST(Pool, SegmentsNeverCrossEpisodeEnds) {
  Pool p = makePool({12, 3, 5, 11});
  // 12 -> starts 0, 5; 3 -> none; 5 -> 15; 11 -> 20, 25 (tails shorter than 5 are dropped).
  EXPECT_EQ(p.segment_starts, (std::vector<std::int64_t>{0, 5, 15, 20, 25}));
  EXPECT_NO_THROW(p.validate());
  p.segment_starts.push_back(10);  // 10..14 runs from episode 0 into episode 1
  EXPECT_THROW(p.validate(), Error);
}

TEST(Pool, SaveLoadRoundTripsEveryField) {
  Pool p = makePool({12, 3, 5, 11});
  std::string path = tempPath("rt.h5");
  savePool(p, path);
  Pool q = loadPool(path);
  EXPECT_EQ(q.env, p.env);
  EXPECT_EQ(q.obs_dim, 2);
  EXPECT_EQ(q.act_dim, 1);
  EXPECT_EQ(q.nq, 1);
  EXPECT_EQ(q.segment_length, 5);
  EXPECT_EQ(q.seed, 7u);
  EXPECT_EQ(q.generator, p.generator);
  EXPECT_EQ(q.observations, p.observations);
  EXPECT_EQ(q.next_observations, p.next_observations);
  EXPECT_EQ(q.actions, p.actions);
  EXPECT_EQ(q.rewards, p.rewards);
  EXPECT_EQ(q.terminals, p.terminals);
  EXPECT_EQ(q.timeouts, p.timeouts);
  EXPECT_EQ(q.qpos, p.qpos);
  EXPECT_EQ(q.qvel, p.qvel);
  EXPECT_EQ(q.segment_starts, p.segment_starts);
  ASSERT_EQ(q.episodes.size(), 4u);
  EXPECT_EQ(q.episodes[2].start, 15);
  EXPECT_EQ(q.episodes[2].tier, Tier::kExpert);
  EXPECT_DOUBLE_EQ(q.episodes[3].ret, 5.5);
  std::remove(path.c_str());
}

TEST(Pool, AppendOffsetsEpisodesAndRebuildsSegments) {
  Pool a = makePool({12});
  Pool b = makePool({6, 5});
  a.append(b);
  ASSERT_EQ(a.episodes.size(), 3u);
  EXPECT_EQ(a.episodes[1].start, 12);
  EXPECT_EQ(a.episodes[2].start, 18);
  EXPECT_EQ(a.segment_starts, (std::vector<std::int64_t>{0, 5, 12, 18}));
  EXPECT_NO_THROW(a.validate());
  Pool c = makePool({5});
  c.obs_dim = 3;
  EXPECT_THROW(a.append(c), Error);
}

TEST(Pool, AppendRefusesAnotherSegmentLength) {
  Pool a = makePool({12});
  Pool b = makePool({10});
  b.segment_length = 4;
  try {
    a.append(b);
    FAIL() << "appended a pool cut into 4-step segments to one of 5";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("segment_length 4"), std::string::npos) << e.what();
  }
  EXPECT_EQ(a.size(), 12u);  // left as it was
}

TEST(Pool, MergeKeepsEveryPartAndNamesItsSources) {
  Pool a = makePool({12});
  Pool b = makePool({6, 5});
  b.generator = R"({"kind":"slow"})";
  const Pool m = mergePools({a, b}, {"a.h5", "b.h5"});
  EXPECT_EQ(m.size(), a.size() + b.size());
  EXPECT_EQ(m.segment_starts, (std::vector<std::int64_t>{0, 5, 12, 18}));
  EXPECT_EQ(m.seed, a.seed);
  EXPECT_EQ(m.generator, R"({"merged":[{"generator":{"kind":"test"},"source":"a.h5"},)"
                         R"({"generator":{"kind":"slow"},"source":"b.h5"}]})");
  EXPECT_NO_THROW(m.validate());
  Pool c = makePool({5});
  c.env = "walker2d";
  try {
    mergePools({a, c}, {"a.h5", "c.h5"});
    FAIL() << "merged a walker2d pool into a hopper pool";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("c.h5"), std::string::npos) << e.what();
  }
  EXPECT_THROW(mergePools({}, {}), Error);
  EXPECT_THROW(mergePools({a}, {}), Error);
}

TEST(Pool, SelectTiersKeepsThoseEpisodesWithTheirTransitions) {
  Pool p = makePool({12, 6, 7, 5});  // tiers random, medium, expert, random
  const Pool r = selectTiers(p, {Tier::kRandom});
  ASSERT_EQ(r.episodes.size(), 2u);
  EXPECT_EQ(r.size(), 17u);
  EXPECT_EQ(r.episodes[1].start, 12);
  EXPECT_EQ(r.episodes[1].length, 5);
  // The second kept episode is p's fourth (start 25): its rows moved as a block.
  EXPECT_EQ(r.observations[12 * 2], p.observations[25 * 2]);
  EXPECT_EQ(r.next_observations[16 * 2 + 1], p.next_observations[29 * 2 + 1]);
  EXPECT_EQ(r.actions[12], p.actions[25]);
  EXPECT_EQ(r.qpos[16], p.qpos[29]);
  EXPECT_EQ(r.terminals[16], p.terminals[29]);
  EXPECT_EQ(r.segment_starts, (std::vector<std::int64_t>{0, 5, 12}));
  EXPECT_EQ(r.generator, R"({"of":{"kind":"test"},"tiers":["random"]})");
  EXPECT_NO_THROW(r.validate());
  const Pool me = selectTiers(p, {Tier::kExpert, Tier::kMedium});
  EXPECT_EQ(me.size(), 13u);
  EXPECT_EQ(me.episodes[0].tier, Tier::kMedium);  // pool order, not the list's
  EXPECT_THROW(selectTiers(p, {Tier::kUnknown}), Error);
}

TEST(Pool, EpisodesFromFlagsSplitOnTerminalsAndTimeouts) {
  std::vector<float> r = {1, 1, 1, 2, 2, 3};
  auto eps = episodesFromFlags(r, {0, 0, 1, 0, 0, 0}, {0, 0, 0, 0, 1, 0}, Tier::kMedium);
  ASSERT_EQ(eps.size(), 3u);
  EXPECT_EQ(eps[0].length, 3);
  EXPECT_EQ(eps[1].start, 3);
  EXPECT_DOUBLE_EQ(eps[1].ret, 4);
  EXPECT_EQ(eps[2].length, 1);
  EXPECT_EQ(eps[2].tier, Tier::kMedium);
}

TEST(Pool, LoadRejectsInconsistentFilesNamingTheKey) {
  Pool p = makePool({12, 8});
  std::string path = tempPath("bad.h5");
  {
    H5File h = H5File::create(path);
    h.write("observations", p.observations, {p.size(), 2});
    std::vector<float> short_actions(p.actions.begin(), p.actions.end() - 1);
    h.write("actions", short_actions, {p.size() - 1, 1});  // one row short
    h.setAttr("/", "env", "hopper");
    h.setAttr("/", "obs_dim", std::int64_t{2});
    h.setAttr("/", "act_dim", std::int64_t{1});
    h.setAttr("/", "segment_length", std::int64_t{5});
    h.setAttr("/", "seed", std::uint64_t{1});
    h.write("next_observations", p.next_observations, {p.size(), 2});
  }
  try {
    loadPool(path);
    ADD_FAILURE() << "short actions accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("actions"), std::string::npos) << e.what();
  }
  p.episodes[1].length = 7;  // covers 19 of 20 transitions
  EXPECT_THROW(savePool(p, path), Error);
  std::remove(path.c_str());
}

TEST(Pool, TruncatedPoolFileGivesAClearError) {
  Pool p = makePool({40, 40, 40});
  std::string path = tempPath("full.h5");
  savePool(p, path);
  std::ifstream in(path, std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::string cut = tempPath("cut.h5");
  std::ofstream(cut, std::ios::binary) << bytes.substr(0, bytes.size() * 2 / 3);
  try {
    loadPool(cut);
    ADD_FAILURE() << "truncated pool loaded";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(cut), std::string::npos) << e.what();
  }
  std::remove(path.c_str());
  std::remove(cut.c_str());
}

}  // namespace
}  // namespace prec::data
