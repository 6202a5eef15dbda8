#include "eval/run_welfare.h"

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "data/label_io.h"
#include "deploy/bundle.h"
#include "deploy/manifest.h"
#include "policy/policy.h"
#include "util/error.h"

namespace prec::eval {

namespace fs = std::filesystem;

namespace {
std::string readFile(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(msg("welfare: cannot read ", path.string()));
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}
}  // namespace

RunWelfare evaluateRunWelfare(const std::string& bundle_dir, const std::string& truth_path,
                              const EvalConfig& config, const users::DescriptorConfig& descriptors,
                              std::uint64_t seed) {
  const deploy::Manifest m =
      deploy::manifestFromJson(readFile(fs::path(bundle_dir) / deploy::kManifestFileName));
  RunWelfare out;
  out.run_id = m.run_id;
  out.env = m.env;
  out.k = m.k;
  std::map<std::string, int> served_index;  // user id -> index into out.served
  for (const deploy::ClusterManifest& c : m.clusters) {
    if (!c.served()) continue;
    policy::Policy p = policy::Policy::load((fs::path(bundle_dir) / c.policy->file).string());
    out.phi.push_back(policyDescriptors(
        m.env, [&p](const float* obs, float* act) { p.act(obs, act); }, config, descriptors, seed));
    for (const std::string& u : c.users) served_index[u] = static_cast<int>(out.served.size());
    out.served.push_back(c.index);
  }
  const data::LabelSet labels = data::loadLabels(truth_path);
  const data::GroundTruth truth = data::loadGroundTruth(truth_path);
  std::vector<Eigen::Vector3d> phis;
  for (const ExpectedDescriptors& e : out.phi) phis.push_back(e.phi);
  std::vector<int> policy_of_user;
  for (const std::string& u : labels.user_ids) {
    const auto it = served_index.find(u);
    if (it == served_index.end())
      throw Error(msg("welfare: user '", u, "' of ", truth_path, " is served by no cluster of ",
                      bundle_dir));
    policy_of_user.push_back(it->second);
    out.cluster_of_user.push_back(out.served[it->second]);
  }
  out.user_ids = labels.user_ids;
  out.utilities = userUtilities(phis, policy_of_user, truth.w);
  out.welfare = welfare(out.utilities, config.egalitarian_fraction);
  return out;
}

std::string welfareMarkdown(const RunWelfare& w, const std::string& command) {
  std::ostringstream o;
  o.precision(3);
  o << std::fixed;
  o << "## Welfare of run " << w.run_id << " (" << w.env << ", K = " << w.k << ")\n\n";
  o << "| cluster | users | E[phi_1] | E[phi_2] | E[phi_3] | segments described |\n";
  o << "|---|---|---|---|---|---|\n";
  for (std::size_t i = 0; i < w.served.size(); ++i) {
    int users = 0;
    for (int c : w.cluster_of_user) users += c == w.served[i];
    o << "| " << w.served[i] << " | " << users << " | " << w.phi[i].phi(0) << " | "
      << w.phi[i].phi(1) << " | " << w.phi[i].phi(2) << " | " << w.phi[i].described << "/"
      << w.phi[i].slots << " |\n";
  }
  o << "\n| utilitarian | egalitarian (worst " << w.welfare.worst_off << ") | Nash |\n|---|---|---|\n";
  o << "| " << w.welfare.utilitarian << " | " << w.welfare.egalitarian << " | " << w.welfare.nash
    << " |\n\n";
  if (!command.empty()) o << "Made by `" << command << "`.\n";
  return o.str();
}

}  // namespace prec::eval
