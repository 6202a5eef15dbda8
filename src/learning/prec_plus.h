#pragma once
// PREC+: PREC's leaky EM and reward heads with three changes of ours, beyond the seed, each
// switchable from the prec_plus: section of a run config (config/paper.yaml documents every
// key; docs/learning.md says what each change measured):
//   - the initial assignment from per-user linear fits on the frozen SPR features
//     (linearFitAssignment below) instead of em.init's method;
//   - the heads' learning rate and minibatch (lr, batch) in place of reward_heads:'s;
//   - `restarts` independent fits, the one with the highest final leaky ELBO kept;
//   - optionally (`features`), each step's raw (s, a) and their squares beside the SPR
//     features, and optionally its squared change from the previous step, as input of the
//     linear fits and the heads (withInputMoments below).
// Everything else (heads, nu, schedule, empty-cluster rule) is PREC's, read from
// reward_heads: and em:. The method registers itself as "PREC+" (prec_plus.cpp).
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "learning/labelled_segments.h"
#include "util/config.h"

namespace prec::learning {

// The name of the linear-fit initialisation as a value of the key `init`.
inline constexpr const char* kLinearFitInit = "linear-fit";
// The values of the key `features`: the frozen SPR features alone (PREC's input), with the
// input moments appended, or with the moments and the squared step differences.
inline constexpr const char* kSprFeatures = "spr";
inline constexpr const char* kSprAndInputMoments = "spr+input-moments";
inline constexpr const char* kSprAndInputMomentsAndDifferences =
    "spr+input-moments+step-differences";

// The prec_plus: section of a run config.
struct PrecPlusConfig {
  // "linear-fit", or the name of a registered clustering method giving the initial z (as
  // em.init does for PREC; neither PREC nor PREC+).
  std::string init;
  double init_l2 = 0;    // ridge on each user's linear-fit weights (not the bias)
  double lr = 0;         // the heads' AdamW learning rate (reward_heads.lr for PREC)
  int batch = 0;         // the heads' minibatch (reward_heads.batch for PREC)
  int restarts = 0;      // independent fits; the highest final F_nu wins
  std::string features;  // one of the three values above
};
// Every key is required; throws prec::Error naming the key and the file.
PrecPlusConfig precPlusConfigFrom(const ConfigSection& section);

// Per user, an l2-regularised logistic regression of its labels on the segment-mean SPR
// features (columns standardised over the labelled segments, plus an unpenalised bias),
// solved by Newton's method; equal labels are the soft target 0.5, skipped ones do not count.
// Returns the N x d weight vectors (a user with no label gets 0). Uses labels only, never phi.
Eigen::MatrixXd linearFitWeights(const LabelledSegments& data, double l2);

// `data` with each step's feature column extended by its (s, a) from data.inputs, z-scored
// per row over every labelled step (a constant row becomes 0), then the squares of those: so
// a linear read-out of segment means sees second moments, which the descriptors' quadratic
// statistics need (docs/results-clustering.md, "What the SPR features carry of phi"). With
// `step_differences` also (z_t - z_{t-1})^2, 0 at a segment's first step (it has no previous
// step in the segment): a per-step reward then sees how fast the state changes, which a
// function of (s, a) alone cannot. Labels are unchanged; `inputs` is dropped. Throws
// prec::Error when data.inputs is empty.
LabelledSegments withInputMoments(const LabelledSegments& data, bool step_differences = false);

// What PREC+'s linear fits and heads see for the key `features` (one of the three values
// above): `data` as it is for spr, else withInputMoments, with the step differences for the
// third value. Throws prec::Error naming the value when it is none of the three, or when it
// needs (s, a) and data.inputs is empty.
LabelledSegments precPlusInput(const LabelledSegments& data, const std::string& features);

// The linear-fit initialisation: linearFitWeights clustered by the shared k-means
// (`kmeans_restarts` k-means++ starts, seeded with `seed`).
std::vector<int> linearFitAssignment(const LabelledSegments& data, int k, double l2,
                                     std::uint64_t seed, int kmeans_restarts);

}  // namespace prec::learning
