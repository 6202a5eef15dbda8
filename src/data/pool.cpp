#include "data/pool.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <memory>

#include <nlohmann/json.hpp>

#include "data/h5file.h"
#include "prec_code_version.h"  // generated at build time (src/cmake/code_version.cmake)
#include "util/error.h"

namespace prec::data {

const char* tierName(Tier t) {
  switch (t) {
    case Tier::kRandom:
      return "random";
    case Tier::kMedium:
      return "medium";
    case Tier::kExpert:
      return "expert";
    default:
      return "unknown";
  }
}

Tier parseTier(const std::string& name) {
  for (Tier t : {Tier::kRandom, Tier::kMedium, Tier::kExpert, Tier::kUnknown})
    if (name == tierName(t)) return t;
  throw Error(msg("tier '", name, "' is not one of random, medium, expert, unknown"));
}

void Pool::append(const Pool& other) {
  if (other.size() == 0) return;
  if (size() == 0 && obs_dim == 0) {
    obs_dim = other.obs_dim;
    act_dim = other.act_dim;
    nq = other.nq;
    nv = other.nv;
    if (env.empty()) env = other.env;
  }
  if (other.env != env || other.obs_dim != obs_dim || other.act_dim != act_dim || other.nq != nq ||
      other.nv != nv)
    throw Error(msg("pool append: env/dims ", other.env, " ", other.obs_dim, "/", other.act_dim,
                    " do not match ", env, " ", obs_dim, "/", act_dim));
  // The segment index is rebuilt with this pool's length: another length would re-cut the
  // other pool's segments without a word.
  if (other.segment_length != segment_length)
    throw Error(msg("pool append: segment_length ", other.segment_length, " does not match ",
                    segment_length));
  auto offset = static_cast<std::int64_t>(size());
  auto cat = [](auto& a, const auto& b) { a.insert(a.end(), b.begin(), b.end()); };
  cat(observations, other.observations);
  cat(actions, other.actions);
  cat(rewards, other.rewards);
  cat(terminals, other.terminals);
  cat(timeouts, other.timeouts);
  cat(next_observations, other.next_observations);
  cat(qpos, other.qpos);
  cat(qvel, other.qvel);
  for (Episode e : other.episodes) {
    e.start += offset;
    episodes.push_back(e);
  }
  rebuildSegments();
}

namespace {
// A pool's generator attribute as JSON, for nesting in a derived pool's; a string that does not
// parse is kept as a string.
nlohmann::json generatorJson(const Pool& pool) {
  nlohmann::json g = nlohmann::json::parse(pool.generator, nullptr, false);
  return g.is_discarded() ? nlohmann::json(pool.generator) : g;
}
}  // namespace

Pool mergePools(const std::vector<Pool>& parts, const std::vector<std::string>& sources) {
  if (parts.empty()) throw Error("pool merge: no pool to merge");
  if (sources.size() != parts.size())
    throw Error(msg("pool merge: ", sources.size(), " source names for ", parts.size(), " pools"));
  Pool merged = parts.front();
  nlohmann::json generators = nlohmann::json::array();
  for (std::size_t i = 0; i < parts.size(); ++i) {
    if (i > 0) {
      try {
        merged.append(parts[i]);
      } catch (const Error& e) {
        throw Error(msg("pool merge: ", sources[i], ": ", e.what()));
      }
    }
    generators.push_back({{"source", sources[i]}, {"generator", generatorJson(parts[i])}});
  }
  merged.generator = nlohmann::json{{"merged", generators}}.dump();
  return merged;
}

Pool selectTiers(const Pool& pool, const std::vector<Tier>& tiers) {
  Pool out;
  out.env = pool.env;
  out.obs_dim = pool.obs_dim;
  out.act_dim = pool.act_dim;
  out.nq = pool.nq;
  out.nv = pool.nv;
  out.segment_length = pool.segment_length;
  out.seed = pool.seed;
  out.code_version = pool.code_version;
  auto copyRows = [](auto& to, const auto& from, std::int64_t start, std::int64_t rows, int dim) {
    if (dim == 0) return;
    to.insert(to.end(), from.begin() + start * dim, from.begin() + (start + rows) * dim);
  };
  nlohmann::json names = nlohmann::json::array();
  for (Tier t : tiers) names.push_back(tierName(t));
  for (const Episode& e : pool.episodes) {
    if (std::find(tiers.begin(), tiers.end(), e.tier) == tiers.end()) continue;
    Episode kept = e;
    kept.start = static_cast<std::int64_t>(out.size());
    copyRows(out.observations, pool.observations, e.start, e.length, pool.obs_dim);
    copyRows(out.next_observations, pool.next_observations, e.start, e.length, pool.obs_dim);
    copyRows(out.actions, pool.actions, e.start, e.length, pool.act_dim);
    copyRows(out.rewards, pool.rewards, e.start, e.length, 1);
    copyRows(out.terminals, pool.terminals, e.start, e.length, 1);
    copyRows(out.timeouts, pool.timeouts, e.start, e.length, 1);
    copyRows(out.qpos, pool.qpos, e.start, e.length, pool.nq);
    copyRows(out.qvel, pool.qvel, e.start, e.length, pool.nv);
    out.episodes.push_back(kept);
  }
  if (out.episodes.empty())
    throw Error(msg("pool select: no episode of the tiers ", names.dump(), " in the pool"));
  out.generator = nlohmann::json{{"tiers", names}, {"of", generatorJson(pool)}}.dump();
  out.rebuildSegments();
  return out;
}

void Pool::rebuildSegments() {
  if (segment_length <= 0) throw Error(msg("segment_length ", segment_length, " is not positive"));
  segment_starts.clear();
  for (const Episode& e : episodes)
    for (std::int64_t s = 0; s + segment_length <= e.length; s += segment_length)
      segment_starts.push_back(e.start + s);
}

namespace {
void checkSize(const char* field, std::size_t got, std::size_t want) {
  if (got != want) throw Error(msg("pool field ", field, ": ", got, " values, expected ", want));
}
}  // namespace

void Pool::validate() const {
  if (obs_dim <= 0 || act_dim <= 0)
    throw Error(msg("pool dims obs_dim ", obs_dim, " act_dim ", act_dim, " must be positive"));
  const std::size_t n = size();
  checkSize("observations", observations.size(), n * obs_dim);
  checkSize("actions", actions.size(), n * act_dim);
  checkSize("terminals", terminals.size(), n);
  checkSize("timeouts", timeouts.size(), n);
  checkSize("next_observations", next_observations.size(), n * obs_dim);
  checkSize("infos/qpos", qpos.size(), n * nq);
  checkSize("infos/qvel", qvel.size(), n * nv);
  std::int64_t next = 0;
  for (std::size_t k = 0; k < episodes.size(); ++k) {
    const Episode& e = episodes[k];
    if (e.start != next || e.length <= 0)
      throw Error(msg("episode ", k, ": start ", e.start, " length ", e.length,
                      " does not continue at transition ", next));
    for (std::int64_t i = e.start; i + 1 < e.start + e.length; ++i)
      if (terminals[i])
        throw Error(msg("episode ", k, ": terminal at transition ", i, " before its end"));
    next += e.length;
  }
  if (static_cast<std::size_t>(next) != n)
    throw Error(msg("episodes cover ", next, " transitions of ", n));
  std::size_t k = 0;
  for (std::size_t j = 0; j < segment_starts.size(); ++j) {
    std::int64_t s = segment_starts[j];
    while (k < episodes.size() && episodes[k].start + episodes[k].length <= s) ++k;
    if (k == episodes.size() || s < episodes[k].start ||
        s + segment_length > episodes[k].start + episodes[k].length)
      throw Error(msg("segment ", j, ": start ", s, " + ", segment_length,
                      " crosses an episode end or lies outside the pool"));
  }
}

std::vector<Episode> episodesFromFlags(const std::vector<float>& rewards,
                                       const std::vector<std::uint8_t>& terminals,
                                       const std::vector<std::uint8_t>& timeouts, Tier tier) {
  checkSize("terminals", terminals.size(), rewards.size());
  checkSize("timeouts", timeouts.size(), rewards.size());
  std::vector<Episode> out;
  Episode cur;
  cur.tier = tier;
  for (std::size_t i = 0; i < rewards.size(); ++i) {
    cur.length += 1;
    cur.ret += rewards[i];
    if (terminals[i] || timeouts[i] || i + 1 == rewards.size()) {
      out.push_back(cur);
      cur.start = static_cast<std::int64_t>(i + 1);
      cur.length = 0;
      cur.ret = 0;
    }
  }
  return out;
}

std::string codeVersion() {
  return PREC_CODE_VERSION;
}

void savePool(const Pool& pool, const std::string& path, int gzip) {
  pool.validate();
  H5File h = H5File::create(path);
  const std::size_t n = pool.size();
  const std::size_t od = pool.obs_dim, ad = pool.act_dim;
  h.write("observations", pool.observations, {n, od}, gzip);
  h.write("actions", pool.actions, {n, ad}, gzip);
  h.write("rewards", pool.rewards, {n}, gzip);
  h.write("terminals", pool.terminals, {n}, gzip);
  h.write("timeouts", pool.timeouts, {n}, gzip);
  h.write("next_observations", pool.next_observations, {n, od}, gzip);
  if (pool.nq > 0) h.write("infos/qpos", pool.qpos, {n, std::size_t(pool.nq)}, gzip);
  if (pool.nv > 0) h.write("infos/qvel", pool.qvel, {n, std::size_t(pool.nv)}, gzip);
  std::vector<std::int64_t> start, length;
  std::vector<std::uint8_t> tier;
  std::vector<double> ret;
  for (const Episode& e : pool.episodes) {
    start.push_back(e.start);
    length.push_back(e.length);
    tier.push_back(static_cast<std::uint8_t>(e.tier));
    ret.push_back(e.ret);
  }
  h.write("episodes/start", start, gzip);
  h.write("episodes/length", length, gzip);
  h.write("episodes/tier", tier, gzip);
  h.write("episodes/return", ret, gzip);
  h.write("segments/start", pool.segment_starts, gzip);
  h.setAttr("/", "env", pool.env);
  h.setAttr("/", "obs_dim", std::int64_t{pool.obs_dim});
  h.setAttr("/", "act_dim", std::int64_t{pool.act_dim});
  h.setAttr("/", "segment_length", std::int64_t{pool.segment_length});
  h.setAttr("/", "seed", pool.seed);
  h.setAttr("/", "generator", pool.generator);
  h.setAttr("/", "code_version", pool.code_version);
}

Pool loadPool(const std::string& path) {
  H5File h = H5File::openRead(path);
  Pool p;
  p.env = h.attrString("/", "env");
  p.obs_dim = static_cast<int>(h.attrInt("/", "obs_dim"));
  p.act_dim = static_cast<int>(h.attrInt("/", "act_dim"));
  p.segment_length = static_cast<int>(h.attrInt("/", "segment_length"));
  p.seed = h.attrUint("/", "seed");
  p.generator = h.hasAttr("/", "generator") ? h.attrString("/", "generator") : "{}";
  p.code_version = h.hasAttr("/", "code_version") ? h.attrString("/", "code_version") : "";
  auto matrix = [&](const char* key, auto tag, int cols) {
    auto a = h.read<decltype(tag)>(key, 2);
    if (static_cast<int>(a.cols()) != cols)
      throw Error(msg(path, ": key '", key, "' has ", a.cols(), " columns, expected ", cols));
    return std::move(a.values);
  };
  p.observations = matrix("observations", float{}, p.obs_dim);
  const auto n = static_cast<long long>(p.observations.size() / std::max(p.obs_dim, 1));
  p.actions = matrix("actions", float{}, p.act_dim);
  p.next_observations = matrix("next_observations", float{}, p.obs_dim);
  if (static_cast<long long>(p.actions.size()) != n * p.act_dim ||
      static_cast<long long>(p.next_observations.size()) != n * p.obs_dim)
    throw Error(msg(path, ": actions/next_observations rows do not match ", n, " observations"));
  p.rewards = h.read1d<float>("rewards", n);
  p.terminals = h.read1d<std::uint8_t>("terminals", n);
  p.timeouts = h.read1d<std::uint8_t>("timeouts", n);
  auto state = [&](const char* key, int* cols, std::vector<double>* out) {
    if (!h.exists(key)) return;  // optional: imports may lack infos/
    auto a = h.read<double>(key, 2);
    if (static_cast<long long>(a.rows()) != n)
      throw Error(msg(path, ": key '", key, "' has ", a.rows(), " rows, expected ", n));
    *cols = static_cast<int>(a.cols());
    *out = std::move(a.values);
  };
  state("infos/qpos", &p.nq, &p.qpos);
  state("infos/qvel", &p.nv, &p.qvel);
  auto start = h.read1d<std::int64_t>("episodes/start");
  const auto e = static_cast<long long>(start.size());
  auto length = h.read1d<std::int64_t>("episodes/length", e);
  auto tier = h.read1d<std::uint8_t>("episodes/tier", e);
  auto ret = h.read1d<double>("episodes/return", e);
  for (long long k = 0; k < e; ++k)
    p.episodes.push_back({start[k], length[k], static_cast<Tier>(tier[k]), ret[k]});
  p.segment_starts = h.read1d<std::int64_t>("segments/start");
  try {
    p.validate();
  } catch (const Error& err) {
    throw Error(msg(path, ": ", err.what()));
  }
  return p;
}

}  // namespace prec::data
