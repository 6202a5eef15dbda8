#pragma once
// The run directory of one training run: where each stage's checkpoint lives, and atomic
// writes (a file counts as written only once it is complete, so a kill at any point leaves
// either the old state or the new one).
#include <filesystem>
#include <functional>
#include <string>

namespace prec::pipeline {

class RunDir {
 public:
  explicit RunDir(std::filesystem::path root) : root_(std::move(root)) {}
  const std::filesystem::path& root() const { return root_; }

  std::filesystem::path request() const { return root_ / "request.json"; }
  std::filesystem::path config() const { return root_ / "config.yaml"; }
  std::filesystem::path labels() const { return root_ / "labels.h5"; }  // the labels used
  std::filesystem::path encoder() const { return root_ / "spr" / "encoder.bin"; }
  std::filesystem::path sprLog() const { return root_ / "spr" / "loss.json"; }
  std::filesystem::path heads(int k) const {
    return root_ / "em" / ("heads_" + std::to_string(k) + ".bin");
  }
  std::filesystem::path emResult() const { return root_ / "em" / "result.json"; }
  std::filesystem::path rewards(int k) const {
    return root_ / "relabel" / ("rewards_" + std::to_string(k) + ".bin");
  }
  std::filesystem::path iqlCheckpoint(int k) const {
    return root_ / "iql" / ("cluster_" + std::to_string(k) + ".ckpt");
  }
  std::filesystem::path policy(int k) const {
    return root_ / "iql" / ("policy_" + std::to_string(k) + ".bin");
  }
  // A candidate policy of snapshot selection, and the scores and choice (selection_<k>.json).
  std::filesystem::path snapshot(int k, long step) const {
    return root_ / "iql" / ("snapshot_" + std::to_string(k) + "_" + std::to_string(step) + ".bin");
  }
  std::filesystem::path selection(int k) const {
    return root_ / "iql" / ("selection_" + std::to_string(k) + ".json");
  }
  std::filesystem::path iqlLog(int k) const {
    return root_ / "iql" / ("losses_" + std::to_string(k) + ".json");
  }
  std::filesystem::path validation() const { return root_ / "validation" / "gate.json"; }
  std::filesystem::path report() const { return root_ / "validation" / "report.md"; }
  std::filesystem::path bundle() const { return root_ / "bundle"; }
  std::filesystem::path timings() const { return root_ / "timings.json"; }

 private:
  std::filesystem::path root_;
};

// Writes `path` through `write(tmp_path)` then renames tmp over path.
void writeAtomically(const std::filesystem::path& path,
                     const std::function<void(const std::string& tmp)>& write);
void writeTextAtomically(const std::filesystem::path& path, const std::string& text);
std::string readText(const std::filesystem::path& path);

}  // namespace prec::pipeline
