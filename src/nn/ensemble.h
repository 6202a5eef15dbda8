#pragma once
// An ensemble of M MLPs of one shape. The ensemble output is the member mean (the reward
// heads' "mean logit"); backward hands each member dMean / M. Members draw independent
// initial weights and dropout masks from one seed. Members are also reachable one by one,
// for callers that train each on its own loss.
#include <vector>

#include "nn/mlp.h"

namespace prec::nn {

template <typename S>
class EnsembleT {
 public:
  EnsembleT() = default;
  EnsembleT(const MlpConfig& config, int members, std::uint64_t seed);

  int size() const { return static_cast<int>(members_.size()); }
  MlpT<S>& member(int m) { return members_[m]; }
  const MlpT<S>& member(int m) const { return members_[m]; }
  Index numParams() const;
  const MlpConfig& config() const { return members_.front().config(); }

  void reserve(Index batch, bool inputGrad = false);
  // Mean of the members' outputs (outputDim × n), valid until the next forward.
  ConstRefT<S> forward(const ConstRefT<S>& x, bool training);
  // Backward of the mean. If inputGrad, returns dLoss/dx summed over members.
  ConstRefT<S> backward(const ConstRefT<S>& dMean, bool inputGrad = false, bool accumulate = false);
  void zeroGrads();

  void write(ByteWriter& out) const;
  static EnsembleT read(ByteReader& in);
  void save(const std::string& path) const;
  static EnsembleT load(const std::string& path);

 private:
  std::vector<MlpT<S>> members_;
  MatrixT<S> mean_, scaled_, dx_;
};

using Ensemble = EnsembleT<float>;

}  // namespace prec::nn
