#include <gtest/gtest.h>
#include <hdf5.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <limits>

#include "data/h5file.h"
#include "data/pool_import.h"
#include "util/error.h"

namespace prec::data {
namespace {

std::string tempPath(const std::string& name) {
  return msg(::testing::TempDir(), "/prec_import_", getpid(), "_", name);
}

// Writes a 1-D bool dataset the way h5py stores numpy bools: an int8 enum {FALSE, TRUE}.
void writeH5pyBools(const std::string& path, const std::string& key,
                    const std::vector<std::int8_t>& v) {
  hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  ASSERT_GE(f, 0);
  hid_t t = H5Tenum_create(H5T_NATIVE_INT8);
  std::int8_t no = 0, yes = 1;
  H5Tenum_insert(t, "FALSE", &no);
  H5Tenum_insert(t, "TRUE", &yes);
  hsize_t n = v.size();
  hid_t s = H5Screate_simple(1, &n, nullptr);
  hid_t lcpl = H5Pcreate(H5P_LINK_CREATE);
  H5Pset_create_intermediate_group(lcpl, 1);
  hid_t d = H5Dcreate2(f, key.c_str(), t, s, lcpl, H5P_DEFAULT, H5P_DEFAULT);
  H5Dwrite(d, t, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
  H5Dclose(d);
  H5Pclose(lcpl);
  H5Sclose(s);
  H5Tclose(t);
  H5Fclose(f);
}

std::vector<float> ramp(int rows, int cols, float scale) {
  std::vector<float> v;
  for (int i = 0; i < rows * cols; ++i) v.push_back(scale * i);
  return v;
}

// A D4RL-layout hopper file: 2 episodes (terminal at 59, timeout at 119), float64 rewards,
// h5py bools, no next_observations (like older D4RL files).
std::string writeD4rl(bool with_next) {
  std::string path = tempPath(with_next ? "d4rl_next.h5" : "d4rl.h5");
  const int n = 120;
  {
    H5File h = H5File::create(path);
    h.write("observations", ramp(n, 11, 0.01f), {n, 11});
    h.write("actions", ramp(n, 3, -0.001f), {n, 3});
    std::vector<double> r(n, 1.0);
    h.write("rewards", r);
    h.write("infos/qpos", std::vector<double>(n * 6, 0.5), {n, 6});
    h.write("infos/qvel", std::vector<double>(n * 6, -0.5), {n, 6});
    if (with_next) h.write("next_observations", ramp(n, 11, 0.02f), {n, 11});
  }
  std::vector<std::int8_t> term(n, 0), tout(n, 0);
  term[59] = 1;
  tout[119] = 1;
  writeH5pyBools(path, "terminals", term);
  writeH5pyBools(path, "timeouts", tout);
  return path;
}

TEST(PoolImport, D4rlLayoutGivesEpisodesSegmentsAndNextObservations) {
  std::string path = writeD4rl(false);
  Pool p = importD4rl(path);
  EXPECT_EQ(p.env, "hopper");
  EXPECT_EQ(p.size(), 120u);
  EXPECT_EQ(p.nq, 6);
  ASSERT_EQ(p.episodes.size(), 2u);
  EXPECT_EQ(p.episodes[0].length, 60);
  EXPECT_DOUBLE_EQ(p.episodes[1].ret, 60.0);
  EXPECT_EQ(p.episodes[0].tier, Tier::kUnknown);
  EXPECT_EQ(p.segment_starts, (std::vector<std::int64_t>{0, 60}));
  EXPECT_EQ(p.terminals[59], 1);
  EXPECT_EQ(p.timeouts[119], 1);
  // s' is the next row inside an episode, and s itself at the episode end.
  EXPECT_FLOAT_EQ(p.next_observations[10 * 11], p.observations[11 * 11]);
  EXPECT_FLOAT_EQ(p.next_observations[59 * 11], p.observations[59 * 11]);
  std::remove(path.c_str());

  path = writeD4rl(true);
  ImportConfig opts;
  opts.tier = Tier::kExpert;
  p = importD4rl(path, opts);
  EXPECT_FLOAT_EQ(p.next_observations[5], 0.02f * 5);
  EXPECT_EQ(p.episodes[1].tier, Tier::kExpert);
  opts.env = "ant";
  EXPECT_THROW(importD4rl(path, opts), Error);  // hopper dims named as ant
  std::remove(path.c_str());
}

TEST(PoolImport, D4rlAmbiguousDimsNeedTheEnvName) {
  std::string path = tempPath("walker_or_cheetah.h5");
  {
    H5File h = H5File::create(path);
    h.write("observations", ramp(10, 17, 1), {10, 17});
    h.write("actions", ramp(10, 6, 1), {10, 6});
    h.write("rewards", std::vector<float>(10, 0));
    h.write("terminals", std::vector<std::uint8_t>(10, 0));
  }
  try {
    importD4rl(path);
    ADD_FAILURE() << "ambiguous dims accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("--env"), std::string::npos) << e.what();
  }
  ImportConfig opts;
  opts.env = "halfcheetah";
  Pool p = importD4rl(path, opts);  // no timeouts key: one episode to the data end
  EXPECT_EQ(p.episodes.size(), 1u);
  std::remove(path.c_str());
}

std::string writeMinari() {
  std::string path = tempPath("main_data.hdf5");
  H5File h = H5File::create(path);
  // Written out of order (10 before 2) to check the numeric episode order.
  for (int id : {10, 2}) {
    int t = id == 2 ? 55 : 30;
    std::string g = msg("episode_", id);
    h.write(g + "/observations", ramp(t + 1, 27, float(id)), {std::size_t(t + 1), 27});
    h.write(g + "/actions", ramp(t, 8, 0.001f), {std::size_t(t), 8});
    h.write(g + "/rewards", std::vector<double>(t, id));
    std::vector<std::uint8_t> term(t, 0);
    if (id == 10) term.back() = 1;
    h.write(g + "/terminations", term);
    h.write(g + "/truncations", std::vector<std::uint8_t>(t, 0));
    h.createGroup(g + "/infos");
  }
  h.setAttr("/", "dataset_id", "mujoco/ant/expert-v0");
  return path;
}

TEST(PoolImport, MinariLayoutSplitsObservationsIntoSAndSPrime) {
  std::string path = writeMinari();
  Pool p = importPool("minari", path);
  EXPECT_EQ(p.env, "ant");
  EXPECT_EQ(p.obs_dim, 27);
  ASSERT_EQ(p.episodes.size(), 2u);
  EXPECT_EQ(p.episodes[0].length, 55);  // episode_2 first
  EXPECT_DOUBLE_EQ(p.episodes[0].ret, 110.0);
  EXPECT_EQ(p.size(), 85u);
  EXPECT_EQ(p.segment_starts, (std::vector<std::int64_t>{0}));
  // s'_t of episode_2 is its observation row t+1.
  EXPECT_FLOAT_EQ(p.next_observations[3 * 27], 2.0f * (4 * 27));
  EXPECT_EQ(p.timeouts[54], 1);   // unflagged end marked as a truncation
  EXPECT_EQ(p.terminals[84], 1);  // episode_10's termination
  std::remove(path.c_str());
}

TEST(PoolImport, BadFilesGiveClearErrors) {
  std::string path = tempPath("bad_minari.hdf5");
  {
    H5File h = H5File::create(path);
    h.write("episode_0/observations", ramp(11, 11, 1), {11, 11});
    h.write("episode_0/actions", ramp(9, 3, 1), {9, 3});  // should be 10 rows
  }
  try {
    importMinari(path);
    ADD_FAILURE() << "short actions accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("episode_0/actions"), std::string::npos) << e.what();
  }
  {
    H5File h = H5File::create(path);
    h.write("observations", ramp(4, 11, 1), {4, 11});
  }
  EXPECT_THROW(importMinari(path), Error);  // no episode groups
  EXPECT_THROW(importD4rl(path), Error);    // no actions
  EXPECT_THROW(importPool("rlds", path), Error);

  std::string full = writeD4rl(true);
  std::ifstream in(full, std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::ofstream(path, std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  try {
    importD4rl(path);
    ADD_FAILURE() << "truncated D4RL file accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
  std::remove(full.c_str());
  std::remove(path.c_str());
}

// One non-finite value anywhere (NaN or infinity, in any float dataset) fails the import with
// the dataset, the row and the column; nothing is written from such a file.
void expectNonFiniteNamed(const std::string& path, const std::string& format,
                          const std::string& where) {
  try {
    importPool(format, path);
    ADD_FAILURE() << where << ": non-finite value accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(where), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("is not finite"), std::string::npos) << e.what();
  }
}

TEST(PoolImport, NonFiniteValuesNameDatasetRowAndColumn) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  const std::string path = tempPath("non_finite.h5");
  const int n = 20;
  // key -> {rows, cols, flat index to spoil, value}
  struct Case {
    const char* key;
    int cols;
    int at;
    float value;
    const char* where;
  };
  for (const Case& c :
       {Case{"observations", 11, 7 * 11 + 4, nan, "'observations' row 7 column 4"},
        Case{"actions", 3, 19 * 3 + 2, -inf, "'actions' row 19 column 2"},
        Case{"rewards", 1, 5, inf, "'rewards' row 5 column 0"},
        Case{"next_observations", 11, 0, nan, "'next_observations' row 0 column 0"}}) {
    {
      H5File h = H5File::create(path);
      auto values = [&](const char* key, int cols) {
        std::vector<float> v = ramp(n, cols, 0.01f);
        if (std::string(key) == c.key) v[c.at] = c.value;
        return v;
      };
      h.write("observations", values("observations", 11), {n, 11});
      h.write("actions", values("actions", 3), {n, 3});
      h.write("rewards", values("rewards", 1));
      h.write("next_observations", values("next_observations", 11), {n, 11});
      h.write("terminals", std::vector<std::uint8_t>(n, 0));
    }
    expectNonFiniteNamed(path, "d4rl", c.where);
  }
  {
    H5File h = H5File::create(path);
    h.write("observations", ramp(n, 11, 0.01f), {n, 11});
    h.write("actions", ramp(n, 3, 0.01f), {n, 3});
    h.write("rewards", std::vector<float>(n, 0));
    h.write("terminals", std::vector<std::uint8_t>(n, 0));
    std::vector<double> qpos(n * 6, 0.5);
    qpos[3 * 6 + 1] = std::nan("");
    h.write("infos/qpos", qpos, {n, 6});
  }
  expectNonFiniteNamed(path, "d4rl", "'infos/qpos' row 3 column 1");
  {
    H5File h = H5File::create(path);
    const int t = 10;
    std::vector<float> obs = ramp(t + 1, 11, 0.01f);
    obs[t * 11 + 10] = nan;  // the last s': only in next_observations, still checked
    h.write("episode_0/observations", obs, {std::size_t(t + 1), 11});
    h.write("episode_0/actions", ramp(t, 3, 0.01f), {std::size_t(t), 3});
    h.write("episode_0/rewards", std::vector<float>(t, 1));
    h.write("episode_0/terminations", std::vector<std::uint8_t>(t, 0));
    h.write("episode_0/truncations", std::vector<std::uint8_t>(t, 0));
    h.setAttr("/", "dataset_id", "mujoco/hopper/expert-v0");
  }
  expectNonFiniteNamed(path, "minari", "'episode_0/observations' row 10 column 10");
  std::remove(path.c_str());
}

}  // namespace
}  // namespace prec::data
