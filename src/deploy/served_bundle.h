#pragma once
// A verified policy bundle held in memory for serving: its manifest, one deployable policy per
// served cluster, the frozen reward heads and SPR encoder for assigning new users, and the
// new-user assigner over the pool's segments. Also the receiving side of a published bundle:
// its files written out as a bundle directory, so it is verified exactly as a bundle on disk.
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "data/pool.h"
#include "deploy/assignment.h"
#include "deploy/bundle.h"
#include "deploy/manifest.h"
#include "policy/policy.h"

namespace prec::deploy {

struct ServedBundle {
  std::string dir;
  Manifest manifest;
  BundleVerdict verdict;
  std::vector<int> served;               // cluster index of each policy
  std::vector<policy::Policy> policies;  // policies[i] serves cluster served[i]
  // Cluster index of each assigner cluster: the served ones and the withheld ones (their heads
  // still assign users, who are then told that their cluster has no validated policy).
  std::vector<int> assignable;
  std::unique_ptr<ClusterAssigner> assigner;  // clusters in `assignable` order

  // Position of `cluster` in `served`, or -1 for a dropped, withheld or unknown cluster.
  int servedIndex(int cluster) const;
  // Cluster index -> the user ids the manifest lists for it.
  std::vector<std::pair<std::string, int>> manifestUsers() const;
};

// Verifies `dir` against the trusted keys, then loads it. The pool must be the one the bundle
// was trained on (its sha256 is in the manifest) and the env the manifest's. Throws
// prec::Error "bundle DIR refused: <reason>" for a refused bundle, or naming what else is wrong.
ServedBundle loadServedBundle(const std::string& dir, const std::vector<PublicKey>& trusted_keys,
                              const data::Pool& pool, const std::string& pool_sha256);

// A bundle as it arrives in a message: the manifest text, the raw signature bytes (empty when
// unsigned) and every other file by its name.
struct ReceivedBundle {
  std::string manifest;
  std::string signature;
  std::vector<std::pair<std::string, std::string>> files;  // name, bytes
};

// Writes a fresh directory `dir` (removing what was there) holding the received bundle, laid out
// as writeBundle lays one out; nothing is checked beyond the file names, which must be plain
// (prec::Error naming "files[i].path" and the value otherwise). verifyBundle judges the rest.
void writeReceivedBundle(const std::string& dir, const ReceivedBundle& bundle);

// Replaces `dst` by a copy of the bundle directory `src`: the copy goes to a sibling and is
// renamed into place, so `dst` always holds one complete bundle.
void persistBundle(const std::string& src, const std::string& dst);

// Why an observation cannot be acted on ("observation: 10 values, the policy takes 11",
// "observation[3]: nan is not finite"), or "" when it can.
std::string observationProblem(const float* values, std::size_t size, int obs_dim);

}  // namespace prec::deploy
