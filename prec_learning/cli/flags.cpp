// Flag parsing shared by every `prec` subcommand (declared in command.h).
#include <exception>
#include <filesystem>

#include "command.h"
#include "util/error.h"

namespace prec::cli {

Flags::Flags(const std::vector<std::string>& args, std::size_t first, std::set<std::string> known)
    : Flags(args, first) {
  known_ = std::move(known);
  for (const auto& [key, value] : values_)
    if (!known_.count(key)) {
      std::string list;
      for (const std::string& k : known_) list += (list.empty() ? "--" : ", --") + k;
      throw Error(msg("unknown flag --", key, " (value '", value, "'); this command takes ",
                      list.empty() ? std::string("no flags") : list));
    }
}

void Flags::ask(const std::string& key) const {
  if (!known_.empty() && !known_.count(key))
    throw Error(msg("flag --", key, " is read but not declared by this command"));
  asked_.insert(key);
}

Flags::Flags(const std::vector<std::string>& args, std::size_t first) {
  for (std::size_t i = first; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a.rfind("--", 0) == 0) {
      std::string key = a.substr(2);
      auto eq = key.find('=');
      if (eq != std::string::npos) {
        values_[key.substr(0, eq)] = key.substr(eq + 1);
      } else if (i + 1 < args.size() && args[i + 1].rfind("--", 0) != 0) {
        values_[key] = args[++i];
      } else {
        values_[key] = "true";
      }
    } else {
      positional_.push_back(a);
    }
  }
}

bool Flags::has(const std::string& key) const {
  ask(key);
  return values_.count(key) > 0;
}

std::string Flags::get(const std::string& key, const std::string& fallback) const {
  ask(key);
  auto it = values_.find(key);
  return it == values_.end() ? fallback : it->second;
}

std::string Flags::require(const std::string& key) const {
  ask(key);
  auto it = values_.find(key);
  if (it == values_.end()) throw Error(msg("missing required flag --", key));
  return it->second;
}

long long Flags::getInt(const std::string& key, long long fallback) const {
  if (!has(key)) return fallback;
  const std::string v = get(key, "");
  try {
    std::size_t used = 0;
    long long x = std::stoll(v, &used);
    if (used != v.size()) throw std::invalid_argument(v);
    return x;
  } catch (const std::exception&) {
    throw Error(msg("flag --", key, ": '", v, "' is not an integer"));
  }
}

double Flags::getDouble(const std::string& key, double fallback) const {
  if (!has(key)) return fallback;
  const std::string v = get(key, "");
  try {
    std::size_t used = 0;
    double x = std::stod(v, &used);
    if (used != v.size()) throw std::invalid_argument(v);
    return x;
  } catch (const std::exception&) {
    throw Error(msg("flag --", key, ": '", v, "' is not a number"));
  }
}

void Flags::rejectUnknown() const {
  for (const auto& [key, value] : values_)
    if (!asked_.count(key)) throw Error(msg("unknown flag --", key, " (value '", value, "')"));
}

std::vector<std::string> splitList(const std::string& text) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (start <= text.size()) {
    const auto comma = text.find(',', start);
    const std::string item = text.substr(start, comma == std::string::npos ? comma : comma - start);
    if (!item.empty()) out.push_back(item);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return out;
}

std::string commandLine(const std::vector<std::string>& args) {
  std::string line = "prec";
  for (const std::string& a : args) {
    const bool plain = !a.empty() && a.find_first_not_of(
                                         "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz"
                                         "0123456789_./,=:+-") == std::string::npos;
    if (plain) {
      line += " " + a;
      continue;
    }
    line += " '";
    for (char c : a) line += c == '\'' ? std::string("'\\''") : std::string(1, c);
    line += "'";
  }
  return line;
}

std::string configDir(const Flags& f) {
  if (f.has("config-dir")) {
    const std::string dir = f.get("config-dir", "");
    if (!std::filesystem::is_directory(dir))
      throw Error(msg("flag --config-dir: '", dir, "' is not a directory"));
    return dir;
  }
  if (std::filesystem::is_directory("config")) return "config";
  const std::string installed = std::string(PREC_INSTALL_PREFIX) + "/share/prec/config";
  if (std::filesystem::is_directory(installed)) return installed;
  throw Error(
      msg("no config folder: neither ./config nor ", installed, " exists; pass --config-dir DIR"));
}

std::string projectDir(const std::string& config_dir) {
  const std::filesystem::path p = std::filesystem::absolute(config_dir).lexically_normal();
  return (p.filename().empty() ? p.parent_path() : p).parent_path().string();
}

std::string configFile(const Flags& f, const std::string& flag, const std::string& name) {
  if (f.has(flag)) return f.get(flag, "");
  return configDir(f) + "/" + name;
}

}  // namespace prec::cli
