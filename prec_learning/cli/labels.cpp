// `prec labels ...`: the collector's label store (src/data/label_store, label_export) without a
// roscore. Thin: parsing and printing only.
//   export   write every stored label to CSV or to an HDF5 label file
//   stats    stored labels per user
#include <cstdio>

#include "command.h"
#include "data/label_export.h"
#include "data/label_store.h"
#include "util/error.h"

namespace prec::cli {
namespace {

const char* kUsage =
    "usage: prec labels export --db FILE --format csv|hdf5 --out FILE\n"
    "       prec labels stats --db FILE\n";

int exportCommand(const Flags& f) {
  const data::LabelStore store(f.require("db"), data::LabelStore::Open::kMustExist);
  const std::string out = f.require("out");
  const auto s = data::exportLabels(store, f.require("format"), out);
  std::printf("wrote %llu labels to %s\n", static_cast<unsigned long long>(s.written), out.c_str());
  if (s.skipped_inline > 0) {
    std::printf("left out %llu labels with an inline segment (no pool row; CSV has them)\n",
                static_cast<unsigned long long>(s.skipped_inline));
  }
  return 0;
}

int statsCommand(const Flags& f) {
  const data::LabelStore store(f.require("db"), data::LabelStore::Open::kMustExist);
  unsigned long long total = 0;
  std::printf("%-24s %8s\n", "user", "labels");
  for (const auto& [user, n] : store.countsByUser()) {
    std::printf("%-24s %8llu\n", user.c_str(), static_cast<unsigned long long>(n));
    total += n;
  }
  std::printf("%-24s %8llu\n", "total", total);
  return 0;
}

int runLabels(const std::vector<std::string>& args) {
  if (args.size() < 2) {
    std::fprintf(stderr, "%s", kUsage);
    return 2;
  }
  const std::string sub = args[1];
  if (sub == "export") return exportCommand(Flags(args, 2, {"db", "format", "out"}));
  if (sub == "stats") return statsCommand(Flags(args, 2, {"db"}));
  std::fprintf(stderr, "prec labels: unknown subcommand '%s'\n%s", sub.c_str(), kUsage);
  return 2;
}

const bool kRegistered = registerCommand(
    {"labels", "export or count the collector's stored labels", &runLabels, kUsage});

}  // namespace
}  // namespace prec::cli
