// How many labels a new user needs to be assigned to the right cluster, with the segments the
// assigner suggests (largest expected drop in assignment entropy) against random segments.
// The bundle's clusters get the mean ground-truth weights of their manifest users (a label file
// with ground truth, e.g. the one the bundle was trained on); a new user's right cluster is the
// one whose mean is nearest to their own weights. New users come from a second label file that
// labels every pool segment (prec users sample --labels <all segments>), so any segment a
// strategy picks has the user's label. For n = 1..max labels it prints, per strategy, the share
// of (user, trial) pairs assigned right, and the first n reaching 90%; --csv writes the curves.
// usage: deploy_active_query_bench --bundle DIR --public-key FILE --pool FILE
//          --members LABELS.h5 --new-users LABELS.h5 [--max-labels 30] [--trials 5] [--csv F]
#include <algorithm>
#include <cstdio>
#include <fstream>
#include <map>
#include <numeric>
#include <random>
#include <string>
#include <vector>

#include "data/label_io.h"
#include "data/pool.h"
#include "deploy/served_bundle.h"
#include "deploy/sha256.h"
#include "deploy/signing.h"
#include "nn/rng.h"
#include "util/error.h"

namespace {

using namespace prec;
constexpr std::uint64_t kStreamQueryOrder = 0xa9e1;  // the random strategy's segment orders
constexpr std::uint64_t kStreamFirstLabel = 0xa9e2;  // the first segment of both strategies

struct NewUser {
  Eigen::Vector3d w;
  std::map<std::int64_t, float> label;  // segment row -> value
};

int nearestCluster(const Eigen::Vector3d& w, const std::vector<Eigen::Vector3d>& centres,
                   const std::vector<int>& served) {
  int best = -1;
  double best_d = 1e300;
  for (std::size_t i = 0; i < served.size(); ++i) {
    const double d = (centres[static_cast<std::size_t>(served[i])] - w).squaredNorm();
    if (d < best_d) best_d = d, best = served[i];
  }
  return best;
}

}  // namespace

int main(int argc, char** argv) {
  std::map<std::string, std::string> flags = {
      {"--max-labels", "30"}, {"--trials", "5"}, {"--csv", ""}};
  try {
    for (int i = 1; i + 1 < argc; i += 2) flags[argv[i]] = argv[i + 1];
    for (const char* need : {"--bundle", "--public-key", "--pool", "--members", "--new-users"})
      if (!flags.count(need)) throw Error(msg(need, ": missing"));
    const int max_labels = std::stoi(flags["--max-labels"]);
    const int trials = std::stoi(flags["--trials"]);
    const data::Pool pool = data::loadPool(flags["--pool"]);
    const deploy::ServedBundle bundle =
        deploy::loadServedBundle(flags["--bundle"], {deploy::loadPublicKey(flags["--public-key"])},
                                 pool, deploy::sha256FileHex(flags["--pool"]));

    // Cluster centres: mean ground-truth weights of each cluster's manifest users.
    const data::LabelSet members = data::loadLabels(flags["--members"]);
    const data::GroundTruth members_truth = data::loadGroundTruth(flags["--members"]);
    std::map<std::string, int> row_of;
    for (std::size_t i = 0; i < members.user_ids.size(); ++i)
      row_of[members.user_ids[i]] = static_cast<int>(i);
    std::vector<Eigen::Vector3d> centres(static_cast<std::size_t>(bundle.manifest.k),
                                         Eigen::Vector3d::Zero());
    for (const auto& c : bundle.manifest.clusters) {
      for (const std::string& u : c.users) {
        if (!row_of.count(u)) throw Error(msg("--members: no user ", u, " of the bundle"));
        centres[static_cast<std::size_t>(c.index)] += members_truth.w.row(row_of[u]).transpose();
      }
      if (!c.users.empty()) centres[static_cast<std::size_t>(c.index)] /= double(c.users.size());
    }

    const data::LabelSet fresh = data::loadLabels(flags["--new-users"]);
    const data::GroundTruth fresh_truth = data::loadGroundTruth(flags["--new-users"]);
    std::vector<NewUser> users(fresh.user_ids.size());
    for (std::size_t i = 0; i < users.size(); ++i) users[i].w = fresh_truth.w.row(i).transpose();
    for (std::size_t m = 0; m < fresh.size(); ++m)
      if (fresh.weight[m] > 0) users[fresh.user[m]].label[fresh.segment[m]] = fresh.value[m];

    std::vector<int> right_random(max_labels + 1, 0), right_active(max_labels + 1, 0);
    int runs = 0;
    for (std::size_t u = 0; u < users.size(); ++u) {
      const NewUser& user = users[u];
      std::vector<std::int64_t> labelled;
      for (const auto& [row, value] : user.label) labelled.push_back(row);
      if (static_cast<int>(labelled.size()) < max_labels)
        throw Error(msg("--new-users: user ", fresh.user_ids[u], " has ", labelled.size(),
                        " labels, --max-labels is ", max_labels));
      const int truth = nearestCluster(user.w, centres, bundle.assignable);
      for (int t = 0; t < trials; ++t, ++runs) {
        std::mt19937_64 rng(nn::deriveSeed(nn::deriveSeed(u, t), kStreamQueryOrder));
        std::vector<std::int64_t> order = labelled;
        std::shuffle(order.begin(), order.end(), rng);
        std::mt19937_64 first_rng(nn::deriveSeed(nn::deriveSeed(u, t), kStreamFirstLabel));
        const std::int64_t first = labelled[first_rng() % labelled.size()];
        // Random: the first `n` of a random order (starting with the shared first segment).
        std::iter_swap(order.begin(), std::find(order.begin(), order.end(), first));
        deploy::UserLabels random_labels, active_labels;
        active_labels.segment.push_back(first);
        active_labels.value.push_back(user.label.at(first));
        for (int n = 1; n <= max_labels; ++n) {
          random_labels.segment.push_back(order[n - 1]);
          random_labels.value.push_back(user.label.at(order[n - 1]));
          const auto r = bundle.assigner->assign(random_labels, 1, 0);
          right_random[n] += bundle.assignable[r.e_step.cluster] == truth;
          const auto a = bundle.assigner->assign(active_labels, 1, 1);
          right_active[n] += bundle.assignable[a.e_step.cluster] == truth;
          const std::int64_t next = a.suggested.front();
          active_labels.segment.push_back(next);
          active_labels.value.push_back(user.label.at(next));
        }
      }
    }
    std::printf("active query: %zu new users x %d trials, bundle %s (k %d), pool %s\n",
                users.size(), trials, bundle.manifest.run_id.c_str(), bundle.manifest.k,
                flags["--pool"].c_str());
    std::printf("%7s %10s %10s\n", "labels", "random", "suggested");
    int reach_random = -1, reach_active = -1;
    std::ofstream csv;
    if (!flags["--csv"].empty()) {
      csv.open(flags["--csv"]);
      csv << "labels,random,suggested\n";
    }
    for (int n = 1; n <= max_labels; ++n) {
      const double pr = double(right_random[n]) / runs, pa = double(right_active[n]) / runs;
      if (reach_random < 0 && pr >= 0.9) reach_random = n;
      if (reach_active < 0 && pa >= 0.9) reach_active = n;
      std::printf("%7d %9.1f%% %9.1f%%\n", n, 100 * pr, 100 * pa);
      if (csv) csv << n << "," << pr << "," << pa << "\n";
    }
    const auto reach = [&](int n) {
      return n < 0 ? std::string("not within ") + flags["--max-labels"] : std::to_string(n);
    };
    std::printf("labels to 90%% right: random %s, suggested %s\n", reach(reach_random).c_str(),
                reach(reach_active).c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "deploy_active_query_bench: %s\n", e.what());
    return 1;
  }
  return 0;
}
