#include "nn/ensemble.h"

#include "nn/rng.h"
#include "util/error.h"

namespace prec::nn {

template <typename S>
EnsembleT<S>::EnsembleT(const MlpConfig& config, int members, std::uint64_t seed) {
  if (members <= 0) throw Error(msg("ensemble members: value ", members, " is not > 0"));
  for (int m = 0; m < members; ++m) members_.emplace_back(config, deriveSeed(seed, m));
}

template <typename S>
Index EnsembleT<S>::numParams() const {
  Index n = 0;
  for (const auto& m : members_) n += m.numParams();
  return n;
}

template <typename S>
void EnsembleT<S>::reserve(Index batch, bool inputGrad) {
  for (auto& m : members_) m.reserve(batch, inputGrad);
  const Index out = members_.front().outputDim();
  if (mean_.cols() < batch) {
    mean_.resize(out, batch);
    scaled_.resize(out, batch);
  }
  if (inputGrad && dx_.cols() < batch) dx_.resize(members_.front().inputDim(), batch);
}

template <typename S>
ConstRefT<S> EnsembleT<S>::forward(const ConstRefT<S>& x, bool training) {
  const Index n = x.cols();
  reserve(n);
  auto mean = mean_.leftCols(n);
  for (int m = 0; m < size(); ++m) {
    const ConstRefT<S> y = members_[m].forward(x, training);
    if (m == 0)
      mean = y;
    else
      mean += y;
  }
  mean *= S(1) / S(size());
  return mean_.leftCols(n);
}

template <typename S>
ConstRefT<S> EnsembleT<S>::backward(const ConstRefT<S>& dMean, bool inputGrad, bool accumulate) {
  const Index n = dMean.cols();
  reserve(n, inputGrad);
  auto scaled = scaled_.leftCols(n);
  scaled = dMean * (S(1) / S(size()));
  auto dx = dx_.leftCols(inputGrad ? n : 0);
  for (int m = 0; m < size(); ++m) {
    const ConstRefT<S> g = members_[m].backward(scaled, inputGrad, accumulate);
    if (!inputGrad) continue;
    if (m == 0)
      dx = g;
    else
      dx += g;
  }
  return dx_.leftCols(inputGrad ? n : 0);
}

template <typename S>
void EnsembleT<S>::zeroGrads() {
  for (auto& m : members_) m.zeroGrads();
}

template <typename S>
void EnsembleT<S>::write(ByteWriter& out) const {
  out.pod<std::uint32_t>(static_cast<std::uint32_t>(members_.size()));
  for (const auto& m : members_) m.write(out);
}

template <typename S>
EnsembleT<S> EnsembleT<S>::read(ByteReader& in) {
  EnsembleT<S> e;
  const auto count = in.pod<std::uint32_t>("ensemble member count");
  if (count == 0 || count > 1024)
    throw Error(msg(in.source(), ": ensemble member count ", count, " is not in [1, 1024]"));
  for (std::uint32_t m = 0; m < count; ++m) {
    e.members_.push_back(MlpT<S>::read(in));
    if (e.members_.back().config().sizes != e.members_.front().config().sizes)
      throw Error(msg(in.source(), ": ensemble member ", m, " has different layer sizes"));
  }
  return e;
}

template <typename S>
void EnsembleT<S>::save(const std::string& path) const {
  saveObject(*this, path, "ensemble");
}

template <typename S>
EnsembleT<S> EnsembleT<S>::load(const std::string& path) {
  return loadObject<EnsembleT<S>>(path, "ensemble");
}

template class EnsembleT<float>;
template class EnsembleT<double>;

}  // namespace prec::nn
