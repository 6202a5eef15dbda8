#include "data/label_export.h"

#include <cstdio>
#include <fstream>
#include <map>

#include "util/error.h"

namespace prec::data {
namespace {

std::string csvQuoted(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

void renameInto(const std::string& tmp, const std::string& path) {
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    throw Error(msg("export ", path, ": cannot rename ", tmp, " into place"));
  }
}

int metaInt(const LabelStore& store, const std::string& key, int fallback) {
  const auto v = store.meta(key);
  if (!v) return fallback;
  try {
    return std::stoi(*v);
  } catch (const std::exception&) {
    throw Error(
        msg("label store ", store.path(), ": meta '", key, "' = '", *v, "' is not an integer"));
  }
}

}  // namespace

ExportSummary exportCsv(const LabelStore& store, const std::string& path) {
  const std::string tmp = path + ".tmp";
  std::ofstream out(tmp, std::ios::trunc);
  if (!out) throw Error(msg("export ", path, ": cannot open ", tmp, " for writing"));
  out << "label_id,user_id,segment_id,value,stamp,has_segment\n";
  ExportSummary summary;
  char stamp[64];
  store.forEach([&](const CollectedLabel& l) {
    std::snprintf(stamp, sizeof(stamp), "%.9f", l.stamp);
    out << csvQuoted(l.label_id) << ',' << csvQuoted(l.user_id) << ',' << csvQuoted(l.segment_id)
        << ',' << l.value << ',' << stamp << ',' << (l.has_segment ? 1 : 0) << '\n';
    ++summary.written;
  });
  out.close();
  if (!out) {
    std::remove(tmp.c_str());
    throw Error(msg("export ", path, ": write failed"));
  }
  renameInto(tmp, path);
  return summary;
}

LabelSet labelSetFromStore(const LabelStore& store, std::uint64_t* skipped_inline) {
  LabelSet set;
  set.meta.env = store.meta("env").value_or("");
  set.meta.pool = store.meta("pool").value_or("");
  set.meta.segment_length = metaInt(store, "segment_length", set.meta.segment_length);
  set.meta.dist = "";  // collected from real users, not drawn from a distribution
  set.meta.noise_level = 0;
  set.meta.seed = 0;
  std::uint64_t skipped = 0;
  std::vector<std::string> label_user;  // user of each exported label, mapped to a row below
  store.forEach([&](const CollectedLabel& l) {
    if (l.has_segment) {
      ++skipped;
      return;
    }
    label_user.push_back(l.user_id);
    // Stored ids were validated as canonical pool rows.
    set.segment.push_back(static_cast<std::int64_t>(std::stoll(l.segment_id)));
    set.value.push_back(l.value);
    set.weight.push_back(1.0f);
  });
  // Sorted user ids, so the same store always exports the same file.
  std::map<std::string, std::int32_t> user_row;
  for (const std::string& u : label_user) user_row.emplace(u, 0);
  for (auto& [user, row] : user_row) {
    row = static_cast<std::int32_t>(set.user_ids.size());
    set.user_ids.push_back(user);
  }
  set.user.reserve(label_user.size());
  for (const std::string& u : label_user) set.user.push_back(user_row.at(u));
  if (skipped_inline) *skipped_inline = skipped;
  return set;
}

ExportSummary exportHdf5(const LabelStore& store, const std::string& path) {
  ExportSummary summary;
  const LabelSet set = labelSetFromStore(store, &summary.skipped_inline);
  const std::string tmp = path + ".tmp";
  try {
    saveLabels(tmp, set);
  } catch (...) {
    std::remove(tmp.c_str());
    throw;
  }
  renameInto(tmp, path);
  summary.written = set.size();
  return summary;
}

ExportSummary exportLabels(const LabelStore& store, const std::string& format,
                           const std::string& path) {
  if (path.empty()) throw Error("export: path is empty");
  if (format == "csv") return exportCsv(store, path);
  if (format == "hdf5") return exportHdf5(store, path);
  throw Error(msg("export: format '", format, "' is not one of csv, hdf5"));
}

}  // namespace prec::data
