#include "eval/run_welfare.h"

#include <algorithm>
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
// E[phi] of the policy in `file`, rolled out in `env` with the evaluation's seeds.
ExpectedDescriptors descriptorsOf(const std::string& file, const std::string& env,
                                  const EvalConfig& config,
                                  const users::DescriptorConfig& descriptors, std::uint64_t seed) {
  policy::Policy p = policy::Policy::load(file);
  return policyDescriptors(
      env, [&p](const float* obs, float* act) { p.act(obs, act); }, config, descriptors, seed);
}

std::vector<Eigen::Vector3d> phisOf(const std::vector<ExpectedDescriptors>& descriptors) {
  std::vector<Eigen::Vector3d> out;
  for (const ExpectedDescriptors& e : descriptors) out.push_back(e.phi);
  return out;
}

// u_i = w_i . E[phi] for the truth file's users `rows`, user rows[j] under phis[policy_of[j]].
Eigen::VectorXd utilitiesOf(const std::vector<Eigen::Vector3d>& phis,
                            const std::vector<int>& policy_of, const std::vector<int>& rows,
                            const Eigen::MatrixXd& w) {
  Eigen::MatrixXd picked(static_cast<Eigen::Index>(rows.size()), w.cols());
  for (std::size_t j = 0; j < rows.size(); ++j)
    picked.row(static_cast<Eigen::Index>(j)) = w.row(rows[j]);
  return userUtilities(phis, policy_of, picked);
}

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
                              std::uint64_t seed,
                              const std::map<int, std::string>& withheld_policies) {
  const deploy::Manifest m =
      deploy::manifestFromJson(readFile(fs::path(bundle_dir) / deploy::kManifestFileName));
  RunWelfare out;
  out.run_id = m.run_id;
  out.env = m.env;
  out.k = m.k;
  std::map<std::string, int> served_index;      // user id -> index into out.served
  std::map<std::string, int> withheld_cluster;  // user id -> its withheld cluster
  for (const deploy::ClusterManifest& c : m.clusters) {
    if (c.withheld) {
      out.withheld.push_back(c.index);
      for (const std::string& u : c.users) withheld_cluster[u] = c.index;
    }
    if (!c.served()) continue;
    out.phi.push_back(descriptorsOf((fs::path(bundle_dir) / c.policy->file).string(), m.env, config,
                                    descriptors, seed));
    for (const std::string& u : c.users) served_index[u] = static_cast<int>(out.served.size());
    out.served.push_back(c.index);
  }
  std::map<int, int> withheld_index;  // withheld cluster -> index into out.withheld_phi
  for (const auto& [cluster, file] : withheld_policies) {
    if (std::find(out.withheld.begin(), out.withheld.end(), cluster) == out.withheld.end())
      throw Error(msg("welfare: cluster ", cluster, " of ", bundle_dir,
                      " is not withheld; only a withheld cluster has a counterfactual policy"));
    withheld_index[cluster] = static_cast<int>(out.withheld_phi.size());
    out.withheld_phi.push_back(descriptorsOf(file, m.env, config, descriptors, seed));
    out.withheld_evaluated.push_back(cluster);
  }
  const data::LabelSet labels = data::loadLabels(truth_path);
  const data::GroundTruth truth = data::loadGroundTruth(truth_path);
  std::vector<int> policy_of_served, served_rows;
  for (std::size_t i = 0; i < labels.user_ids.size(); ++i) {
    const std::string& u = labels.user_ids[i];
    const auto it = served_index.find(u);
    if (it != served_index.end()) {
      policy_of_served.push_back(it->second);
      served_rows.push_back(static_cast<int>(i));
      out.cluster_of_user.push_back(out.served[it->second]);
    } else if (const auto w = withheld_cluster.find(u); w != withheld_cluster.end()) {
      out.cluster_of_user.push_back(w->second);
    } else {
      throw Error(
          msg("welfare: user '", u, "' of ", truth_path, " is in no cluster of ", bundle_dir));
    }
  }
  out.user_ids = labels.user_ids;
  out.served_users = static_cast<int>(served_rows.size());
  out.utilities = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(labels.user_ids.size()));
  if (!served_rows.empty()) {
    const Eigen::VectorXd u = utilitiesOf(phisOf(out.phi), policy_of_served, served_rows, truth.w);
    for (std::size_t j = 0; j < served_rows.size(); ++j)
      out.utilities[served_rows[j]] = u[static_cast<Eigen::Index>(j)];
    out.served_welfare = welfare(u, config.egalitarian_fraction);
  }
  out.welfare = welfare(out.utilities, config.egalitarian_fraction);

  // A user's cluster is served or withheld, never both (checkManifest), so the users of an
  // evaluated withheld cluster are exactly the rows below.
  std::vector<int> policy_of_withheld, withheld_rows;
  for (std::size_t i = 0; i < labels.user_ids.size(); ++i) {
    const auto it = withheld_index.find(out.cluster_of_user[i]);
    if (it == withheld_index.end()) continue;
    policy_of_withheld.push_back(it->second);
    withheld_rows.push_back(static_cast<int>(i));
  }
  out.withheld_users = static_cast<int>(withheld_rows.size());
  if (!withheld_rows.empty())
    out.withheld_welfare =
        welfare(utilitiesOf(phisOf(out.withheld_phi), policy_of_withheld, withheld_rows, truth.w),
                config.egalitarian_fraction);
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
  for (int c : w.withheld) {
    int users = 0;
    for (int cu : w.cluster_of_user) users += cu == c;
    const auto at = std::find(w.withheld_evaluated.begin(), w.withheld_evaluated.end(), c);
    if (at == w.withheld_evaluated.end()) {
      o << "| " << c << " (withheld: failed the gate) | " << users << " | - | - | - | - |\n";
      continue;
    }
    const ExpectedDescriptors& e = w.withheld_phi[at - w.withheld_evaluated.begin()];
    o << "| " << c << " (withheld: failed the gate; its policy rolled out, not served) | " << users
      << " | " << e.phi(0) << " | " << e.phi(1) << " | " << e.phi(2) << " | " << e.described << "/"
      << e.slots << " |\n";
  }
  o << "\n| users | utilitarian | egalitarian | Nash |\n|---|---|---|---|\n";
  o << "| all " << w.user_ids.size() << " (worst " << w.welfare.worst_off << ")"
    << (w.withheld.empty() ? "" : ", withheld ones at u = 0") << " | " << w.welfare.utilitarian
    << " | " << w.welfare.egalitarian << " | " << w.welfare.nash << " |\n";
  if (!w.withheld.empty() && w.served_users > 0)
    o << "| the " << w.served_users << " served (worst " << w.served_welfare.worst_off << ") | "
      << w.served_welfare.utilitarian << " | " << w.served_welfare.egalitarian << " | "
      << w.served_welfare.nash << " |\n";
  if (w.withheld_users > 0)
    o << "| the " << w.withheld_users << " withheld, had their cluster's policy served them (worst "
      << w.withheld_welfare.worst_off << "; not in the rows above) | "
      << w.withheld_welfare.utilitarian << " | " << w.withheld_welfare.egalitarian << " | "
      << w.withheld_welfare.nash << " |\n";
  o << "\n";
  if (!command.empty()) o << "Made by `" << command << "`.\n";
  return o.str();
}

}  // namespace prec::eval
