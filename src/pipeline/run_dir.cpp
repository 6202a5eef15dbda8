#include "pipeline/run_dir.h"

#include <fstream>
#include <sstream>

#include "util/error.h"

namespace prec::pipeline {

void writeAtomically(const std::filesystem::path& path,
                     const std::function<void(const std::string& tmp)>& write) {
  std::filesystem::create_directories(path.parent_path());
  const std::filesystem::path tmp = path.string() + ".tmp";
  write(tmp.string());
  std::filesystem::rename(tmp, path);
}

void writeTextAtomically(const std::filesystem::path& path, const std::string& text) {
  writeAtomically(path, [&](const std::string& tmp) {
    std::ofstream out(tmp, std::ios::binary);
    out << text;
    out.flush();
    if (!out) throw Error(msg("run directory: cannot write ", tmp));
  });
}

std::string readText(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(msg("run directory: cannot read ", path.string()));
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace prec::pipeline
