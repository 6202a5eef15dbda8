#include "deploy/manifest.h"

#include <cmath>
#include <limits>
#include <set>

#include <nlohmann/json.hpp>

#include "deploy/sha256.h"
#include "util/error.h"

namespace prec::deploy {
namespace {

using nlohmann::json;

// Thrown inside this file only and turned into a ManifestProblem at the boundary.
struct FieldError {
  std::string field;
  std::string why;
};

json numberOrNull(double x) {
  return std::isfinite(x) ? json(x) : json(nullptr);
}

json fileRefJson(const BundleFileRef& ref) {
  return json{{"file", ref.file}, {"sha256", ref.sha256}};
}

json optionalFileRefJson(const std::optional<BundleFileRef>& ref) {
  return ref ? fileRefJson(*ref) : json(nullptr);
}

const char* typeName(const json& j) {
  return j.type_name();
}

// Reads the fields of one JSON object, naming each by its path, and fails on fields it was not
// asked for.
class ObjectReader {
 public:
  ObjectReader(const json& object, std::string path) : object_(object), path_(std::move(path)) {
    if (!object_.is_object())
      throw FieldError{path_.empty() ? "(top level)" : path_,
                       msg("is ", typeName(object_), ", expected an object")};
  }

  std::string field(const std::string& key) const {
    return path_.empty() ? key : path_ + "." + key;
  }

  const json& at(const std::string& key) {
    seen_.insert(key);
    const auto it = object_.find(key);
    if (it == object_.end()) throw FieldError{field(key), "missing"};
    return *it;
  }

  std::string string(const std::string& key) {
    const json& j = at(key);
    if (!j.is_string()) throw wrongType(key, j, "a string");
    return j.get<std::string>();
  }

  bool boolean(const std::string& key) {
    const json& j = at(key);
    if (!j.is_boolean()) throw wrongType(key, j, "true or false");
    return j.get<bool>();
  }

  int integer(const std::string& key) {
    const json& j = at(key);
    if (!j.is_number_integer() || j.get<long long>() < std::numeric_limits<int>::min() ||
        j.get<long long>() > std::numeric_limits<int>::max())
      throw wrongType(key, j, "an integer");
    return j.get<int>();
  }

  double numberOrNaN(const std::string& key) {
    const json& j = at(key);
    if (j.is_null()) return std::numeric_limits<double>::quiet_NaN();
    if (!j.is_number()) throw wrongType(key, j, "a number or null");
    return j.get<double>();
  }

  const json& array(const std::string& key) {
    const json& j = at(key);
    if (!j.is_array()) throw wrongType(key, j, "an array");
    return j;
  }

  void rejectUnknown() const {
    for (auto it = object_.begin(); it != object_.end(); ++it)
      if (!seen_.count(it.key())) throw FieldError{field(it.key()), "unknown field"};
  }

 private:
  FieldError wrongType(const std::string& key, const json& j, const char* expected) const {
    return FieldError{field(key), msg("is ", j.dump(), ", expected ", expected)};
  }

  const json& object_;
  std::string path_;
  std::set<std::string> seen_;
};

BundleFileRef readFileRef(const json& j, const std::string& path) {
  ObjectReader r(j, path);
  BundleFileRef ref;
  ref.file = r.string("file");
  ref.sha256 = r.string("sha256");
  r.rejectUnknown();
  return ref;
}

std::optional<BundleFileRef> readOptionalFileRef(ObjectReader& parent, const std::string& key) {
  const json& j = parent.at(key);
  if (j.is_null()) return std::nullopt;
  return readFileRef(j, parent.field(key));
}

ValidationCheck readCheck(const json& j, const std::string& path) {
  ObjectReader r(j, path);
  ValidationCheck check;
  check.name = r.string("name");
  check.threshold = r.numberOrNaN("threshold");
  check.value = r.numberOrNaN("value");
  check.passed = r.boolean("passed");
  check.detail = r.string("detail");
  r.rejectUnknown();
  return check;
}

ClusterManifest readCluster(const json& j, const std::string& path) {
  ObjectReader r(j, path);
  ClusterManifest cluster;
  cluster.index = r.integer("index");
  const json& users = r.array("users");
  for (std::size_t i = 0; i < users.size(); ++i) {
    if (!users[i].is_string())
      throw FieldError{msg(r.field("users"), "[", i, "]"),
                       msg("is ", users[i].dump(), ", expected a string")};
    cluster.users.push_back(users[i].get<std::string>());
  }
  cluster.empty = r.boolean("empty");
  cluster.withheld = r.boolean("withheld");
  cluster.policy = readOptionalFileRef(r, "policy");
  cluster.head = readOptionalFileRef(r, "head");
  ObjectReader v(r.at("validation"), r.field("validation"));
  cluster.validation.passed = v.boolean("passed");
  const json& checks = v.array("checks");
  for (std::size_t i = 0; i < checks.size(); ++i)
    cluster.validation.checks.push_back(readCheck(checks[i], msg(v.field("checks"), "[", i, "]")));
  v.rejectUnknown();
  r.rejectUnknown();
  return cluster;
}

Manifest readManifest(const json& j) {
  ObjectReader r(j, "");
  Manifest m;
  m.format_version = r.integer("format_version");
  if (m.format_version != kManifestFormatVersion)
    throw FieldError{"format_version",
                     msg("is ", m.format_version, ", this build reads ", kManifestFormatVersion)};
  m.run_id = r.string("run_id");
  m.k = r.integer("k");
  m.env = r.string("env");
  ObjectReader config(r.at("config"), "config");
  m.config_text = config.string("text");
  m.config_sha256 = config.string("sha256");
  config.rejectUnknown();
  m.pool_sha256 = r.string("pool_sha256");
  m.labels_sha256 = r.string("labels_sha256");
  m.code_version = r.string("code_version");
  ObjectReader seeds(r.at("seeds"), "seeds");
  for (auto it = r.at("seeds").begin(); it != r.at("seeds").end(); ++it) {
    const json& seed = seeds.at(it.key());
    if (!seed.is_number_unsigned())
      throw FieldError{seeds.field(it.key()), msg("is ", seed.dump(), ", expected a seed >= 0")};
    m.seeds[it.key()] = seed.get<std::uint64_t>();
  }
  const json& clusters = r.array("clusters");
  for (std::size_t i = 0; i < clusters.size(); ++i)
    m.clusters.push_back(readCluster(clusters[i], msg("clusters[", i, "]")));
  m.encoder = readFileRef(r.at("encoder"), "encoder");
  m.report = readFileRef(r.at("report"), "report");
  r.rejectUnknown();
  return m;
}

std::optional<ManifestProblem> checkFileRef(const BundleFileRef& ref, const std::string& field,
                                            std::set<std::string>& names) {
  if (!isPlainBundleFileName(ref.file))
    return ManifestProblem{field + ".file", msg("'", ref.file, "' is not a plain file name")};
  if (!names.insert(ref.file).second)
    return ManifestProblem{field + ".file", msg("'", ref.file, "' is named twice")};
  if (!isSha256Hex(ref.sha256))
    return ManifestProblem{field + ".sha256", msg("'", ref.sha256, "' is not a sha256")};
  return std::nullopt;
}

}  // namespace

bool isPlainBundleFileName(const std::string& name) {
  if (name.empty() || name.front() == '.' || name == "manifest.json" || name == "manifest.sig")
    return false;
  for (const char c : name)
    if (!((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '.' ||
          c == '_' || c == '-'))
      return false;
  return true;
}

std::string manifestToJson(const Manifest& m) {
  json clusters = json::array();
  for (const ClusterManifest& c : m.clusters) {
    json checks = json::array();
    for (const ValidationCheck& check : c.validation.checks)
      checks.push_back(json{{"name", check.name},
                            {"threshold", numberOrNull(check.threshold)},
                            {"value", numberOrNull(check.value)},
                            {"passed", check.passed},
                            {"detail", check.detail}});
    clusters.push_back(json{{"index", c.index},
                            {"users", c.users},
                            {"empty", c.empty},
                            {"withheld", c.withheld},
                            {"policy", optionalFileRefJson(c.policy)},
                            {"head", optionalFileRefJson(c.head)},
                            {"validation", {{"passed", c.validation.passed}, {"checks", checks}}}});
  }
  json seeds = json::object();
  for (const auto& [name, seed] : m.seeds) seeds[name] = seed;
  const json j{{"format_version", m.format_version},
               {"run_id", m.run_id},
               {"k", m.k},
               {"env", m.env},
               {"config", {{"text", m.config_text}, {"sha256", m.config_sha256}}},
               {"pool_sha256", m.pool_sha256},
               {"labels_sha256", m.labels_sha256},
               {"code_version", m.code_version},
               {"seeds", seeds},
               {"clusters", clusters},
               {"encoder", fileRefJson(m.encoder)},
               {"report", fileRefJson(m.report)}};
  return j.dump(2) + "\n";
}

std::optional<ManifestProblem> parseManifest(const std::string& json_text, Manifest* out) {
  json j;
  try {
    j = json::parse(json_text);
  } catch (const json::parse_error& e) {
    return ManifestProblem{"manifest.json", msg("not valid JSON (byte ", e.byte, ")")};
  }
  try {
    Manifest m = readManifest(j);
    if (auto problem = checkManifest(m)) return problem;
    if (out) *out = std::move(m);
    return std::nullopt;
  } catch (const FieldError& e) {
    return ManifestProblem{e.field, e.why};
  }
}

Manifest manifestFromJson(const std::string& json_text) {
  Manifest m;
  if (auto problem = parseManifest(json_text, &m))
    throw Error(msg("manifest: ", problem->field, ": ", problem->why));
  return m;
}

std::optional<ManifestProblem> checkManifest(const Manifest& m) {
  if (m.format_version != kManifestFormatVersion)
    return ManifestProblem{"format_version", msg("is ", m.format_version, ", this build reads ",
                                                 kManifestFormatVersion)};
  if (m.k < 1) return ManifestProblem{"k", msg("is ", m.k, ", expected at least 1")};
  if (m.clusters.size() != static_cast<std::size_t>(m.k))
    return ManifestProblem{"clusters", msg("has ", m.clusters.size(), " entries, k is ", m.k)};
  if (!isSha256Hex(m.config_sha256))
    return ManifestProblem{"config.sha256", msg("'", m.config_sha256, "' is not a sha256")};
  std::set<std::string> names;
  std::set<std::string> users;
  for (std::size_t i = 0; i < m.clusters.size(); ++i) {
    const ClusterManifest& c = m.clusters[i];
    const std::string field = msg("clusters[", i, "]");
    if (c.index != static_cast<int>(i))
      return ManifestProblem{field + ".index", msg("is ", c.index, ", expected ", i)};
    if (c.empty != c.users.empty())
      return ManifestProblem{field + ".empty", msg("is ", c.empty ? "true" : "false", " with ",
                                                   c.users.size(), " users")};
    for (const std::string& user : c.users)
      if (!users.insert(user).second)
        return ManifestProblem{field + ".users", msg("user '", user, "' is in two clusters")};
    // A withheld cluster keeps its head (it still assigns users) but carries no policy.
    if (c.policy.has_value() != c.head.has_value() && !(c.withheld && c.head && !c.policy))
      return ManifestProblem{field + (c.policy ? ".head" : ".policy"),
                             "missing (policy and head come together)"};
    if (!c.empty && !c.served() && !c.withheld)
      return ManifestProblem{field + ".policy", "missing for a cluster with users (not withheld)"};
    if (c.withheld && c.served())
      return ManifestProblem{field + ".withheld", "is true for a cluster whose policy is bundled"};
    if (c.withheld && c.validation.passed)
      return ManifestProblem{field + ".withheld", "is true for a cluster that passed the gate"};
    if (c.policy)
      if (auto p = checkFileRef(*c.policy, field + ".policy", names)) return p;
    if (c.head)
      if (auto p = checkFileRef(*c.head, field + ".head", names)) return p;
  }
  if (auto p = checkFileRef(m.encoder, "encoder", names)) return p;
  if (auto p = checkFileRef(m.report, "report", names)) return p;
  return std::nullopt;
}

}  // namespace prec::deploy
