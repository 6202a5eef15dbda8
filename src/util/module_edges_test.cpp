// Module edges the build cannot express: every module sees the whole src/ include root, so a
// missing link alone does not stop an include of header-only code. This scan does:
//   - nothing under src/learning includes src/users (learning must never read ground truth);
//   - nothing under src/ includes a ROS header (nodes are the only ROS code).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <string>
#include <vector>

namespace prec {
namespace {

namespace fs = std::filesystem;

// src/, found from this file's own path (CMake compiles sources by absolute path).
fs::path sourceRoot() {
  return fs::path(__FILE__).parent_path().parent_path();
}

// "path:line: text" of every include under `dir` that matches `pattern`.
std::vector<std::string> includesMatching(const fs::path& dir, const std::regex& pattern) {
  std::vector<std::string> hits;
  for (const auto& entry : fs::recursive_directory_iterator(dir)) {
    const std::string ext = entry.path().extension().string();
    if (!entry.is_regular_file() || (ext != ".h" && ext != ".hpp" && ext != ".cpp")) continue;
    std::ifstream in(entry.path());
    std::string line;
    for (int n = 1; std::getline(in, line); ++n)
      if (std::regex_search(line, pattern))
        hits.push_back(entry.path().string() + ":" + std::to_string(n) + ": " + line);
  }
  return hits;
}

std::string joined(const std::vector<std::string>& lines) {
  std::string out;
  for (const auto& l : lines) out += "  " + l + "\n";
  return out;
}

const std::regex kUsersInclude(R"(^\s*#\s*include\s*[<"](\.\./)*users/)");
// roscpp and the usual ROS client packages, and any *_msgs / *_srvs message package.
const std::regex kRosInclude(
    R"(^\s*#\s*include\s*[<"](ros|rosbag|roscpp|rosconsole|nodelet|pluginlib|actionlib|)"
    R"(tf|tf2|tf2_ros|image_transport|message_filters|dynamic_reconfigure|xmlrpcpp|)"
    R"([A-Za-z0-9_]+_msgs|[A-Za-z0-9_]+_srvs)/)");

TEST(ModuleEdges, SourceRootIsFound) {
  ASSERT_TRUE(fs::is_directory(sourceRoot() / "learning")) << sourceRoot();
  ASSERT_TRUE(fs::is_directory(sourceRoot() / "users")) << sourceRoot();
}

TEST(ModuleEdges, LearningNeverIncludesUsers) {
  const auto hits = includesMatching(sourceRoot() / "learning", kUsersInclude);
  EXPECT_TRUE(hits.empty()) << "learning must not include users (ground truth):\n" << joined(hits);
}

TEST(ModuleEdges, CoreNeverIncludesRos) {
  const auto hits = includesMatching(sourceRoot(), kRosInclude);
  EXPECT_TRUE(hits.empty()) << "src/ must not include ROS headers:\n" << joined(hits);
}

// The patterns themselves, so a broken regex cannot pass the scans above by matching nothing.
TEST(ModuleEdges, PatternsCatchTheForbiddenForms) {
  EXPECT_TRUE(std::regex_search("#include \"users/noise.h\"", kUsersInclude));
  EXPECT_TRUE(std::regex_search("  #  include <users/spread.h>", kUsersInclude));
  EXPECT_TRUE(std::regex_search("#include \"../users/noise.h\"", kUsersInclude));
  EXPECT_FALSE(std::regex_search("#include \"learning/leaky_em.h\"", kUsersInclude));
  EXPECT_FALSE(std::regex_search("f.writeStrings(\"users/ids\", ids);", kUsersInclude));
  EXPECT_TRUE(std::regex_search("#include <ros/ros.h>", kRosInclude));
  EXPECT_TRUE(std::regex_search("#include <prec_msgs/LabelAck.h>", kRosInclude));
  EXPECT_TRUE(std::regex_search("#include <std_srvs/Trigger.h>", kRosInclude));
  EXPECT_FALSE(std::regex_search("#include <Eigen/Core>", kRosInclude));
  EXPECT_FALSE(std::regex_search("#include \"nn/rng.h\"", kRosInclude));
}

}  // namespace
}  // namespace prec
