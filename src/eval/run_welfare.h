#pragma once
// What each user gets from a trained run: every served cluster's policy is rolled out
// (seeded), E[phi] per policy, u_i = w_i . E[phi] under the policy of the cluster that serves
// user i (the bundle's manifest), and the run's welfare. Ground truth (w) comes from the
// scripted users' label file; the run itself never saw it.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "eval/welfare.h"

namespace prec::eval {

struct RunWelfare {
  std::string run_id, env;
  int k = 0;
  std::vector<int> served;               // cluster indices with a policy
  std::vector<ExpectedDescriptors> phi;  // per served cluster, in `served` order
  std::vector<std::string> user_ids;     // the truth file's users, in its order
  std::vector<int> withheld;             // cluster indices withheld (failed the gate)
  std::vector<int> cluster_of_user;      // per user
  // Per user; a user of a withheld cluster gets no policy, so u = 0.
  Eigen::VectorXd utilities;
  Welfare welfare;         // over every user
  Welfare served_welfare;  // over the users a policy serves (== welfare when none is withheld)
  int served_users = 0;
  // Counterfactual, only when the withheld clusters' policy files are given: what their users
  // would have got had the gate let those policies through (never part of `welfare`).
  std::vector<int> withheld_evaluated;            // withheld clusters whose policy was rolled out
  std::vector<ExpectedDescriptors> withheld_phi;  // in `withheld_evaluated` order
  Welfare withheld_welfare;                       // over those clusters' users
  int withheld_users = 0;
};

// `bundle_dir` holds the run's bundle (manifest.json names each cluster's users and policy
// file); `truth_path` is the label file with ground_truth/. `withheld_policies` (cluster ->
// policy file, e.g. the run's iql/policy_<k>.bin) adds the counterfactual welfare of those
// withheld clusters. Throws prec::Error naming the user when a user of the truth file is
// served by no cluster, the cluster when a given one is not withheld, or the file when one is
// unreadable.
RunWelfare evaluateRunWelfare(const std::string& bundle_dir, const std::string& truth_path,
                              const EvalConfig& config, const users::DescriptorConfig& descriptors,
                              std::uint64_t seed,
                              const std::map<int, std::string>& withheld_policies = {});

// The Markdown table of a RunWelfare (per cluster E[phi] and users; the three welfare figures).
std::string welfareMarkdown(const RunWelfare& w, const std::string& command);

}  // namespace prec::eval
