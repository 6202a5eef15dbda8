#include "pipeline/em_checkpoint.h"

#include <filesystem>

#include <nlohmann/json.hpp>

#include "learning/elbo_log_json.h"
#include "util/error.h"

namespace prec::pipeline {

using nlohmann::json;

namespace {

json matrixJson(const Eigen::MatrixXd& m) {
  json rows = json::array();
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    json row = json::array();
    for (Eigen::Index j = 0; j < m.cols(); ++j) row.push_back(m(i, j));
    rows.push_back(row);
  }
  return rows;
}

Eigen::MatrixXd matrixFrom(const json& rows, int cols, const std::string& field) {
  Eigen::MatrixXd m(static_cast<Eigen::Index>(rows.size()), cols);
  for (std::size_t i = 0; i < rows.size(); ++i) {
    if (rows[i].size() != static_cast<std::size_t>(cols))
      throw Error(msg("em checkpoint: ", field, " row ", i, " has ", rows[i].size(),
                      " values, not ", cols));
    for (int j = 0; j < cols; ++j) m(static_cast<Eigen::Index>(i), j) = rows[i][j].get<double>();
  }
  return m;
}

}  // namespace

bool hasEmCheckpoint(const RunDir& dir, int k) {
  if (!std::filesystem::exists(dir.emResult())) return false;
  for (int c = 0; c < k; ++c)
    if (!std::filesystem::exists(dir.heads(c))) return false;
  return true;
}

void saveEmCheckpoint(const RunDir& dir, const learning::RewardHeads& heads,
                      const EmCheckpoint& em) {
  for (int c = 0; c < heads.numClusters(); ++c)
    writeAtomically(dir.heads(c), [&](const std::string& tmp) { heads.head(c).save(tmp); });
  json j;
  j["user_ids"] = em.user_ids;
  j["k"] = heads.numClusters();
  j["z"] = em.result.z;
  j["gamma"] = matrixJson(em.result.gamma);
  j["log_lik"] = matrixJson(em.result.log_lik);
  j["elbo_log"] = learning::elboLogJson(em.result.elbo_log);
  // The result file is written last: its presence marks the stage as finished.
  writeTextAtomically(dir.emResult(), j.dump(1));
}

EmCheckpoint loadEmCheckpoint(const RunDir& dir, learning::RewardHeads& heads) {
  const json j = json::parse(readText(dir.emResult()));
  const int k = j.at("k").get<int>();
  if (k != heads.numClusters())
    throw Error(msg("em checkpoint ", dir.emResult().string(), ": k ", k, " but the run has ",
                    heads.numClusters()));
  for (int c = 0; c < k; ++c) heads.head(c) = nn::Ensemble::load(dir.heads(c).string());
  EmCheckpoint em;
  em.user_ids = j.at("user_ids").get<std::vector<std::string>>();
  em.result.z = j.at("z").get<std::vector<int>>();
  em.result.gamma = matrixFrom(j.at("gamma"), k, "gamma");
  em.result.log_lik = matrixFrom(j.at("log_lik"), k, "log_lik");
  for (const json& r : j.at("elbo_log"))
    em.result.elbo_log.push_back({r.at("iteration").get<int>(), r.at("phase").get<std::string>(),
                                  r.at("elbo").get<double>(), r.at("non_empty").get<int>(),
                                  r.at("reassigned").get<int>(), r.at("loss").get<double>()});
  return em;
}

}  // namespace prec::pipeline
