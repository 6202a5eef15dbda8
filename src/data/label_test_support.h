#pragma once
// Helpers shared by the data_label_* tests: a scratch directory removed at the end, and
// labels that pass validation against the tiny Hopper registry.
#include <stdlib.h>

#include <filesystem>
#include <stdexcept>
#include <string>

#include "data/collected_label.h"
#include "data/segment_registry.h"

namespace prec::data::testing {

class ScratchDir {
 public:
  ScratchDir() {
    std::string templ = (std::filesystem::temp_directory_path() / "prec_label_XXXXXX").string();
    if (mkdtemp(templ.data()) == nullptr) throw std::runtime_error("mkdtemp failed: " + templ);
    path_ = templ;
  }
  ~ScratchDir() { std::filesystem::remove_all(path_); }
  std::string file(const std::string& name) const { return (path_ / name).string(); }

 private:
  std::filesystem::path path_;
};

// Hopper dims, 6 registered segments ("0".."5"), as in test/fixtures/tiny_pool_hopper.h5.
inline SegmentRegistry tinyRegistry() {
  return SegmentRegistry("hopper", 11, 3, 6, 50);
}

inline CollectedLabel validLabel(const std::string& id, const std::string& user = "alice",
                                 const std::string& segment = "3", float value = 1.0f) {
  CollectedLabel l;
  l.label_id = id;
  l.user_id = user;
  l.segment_id = segment;
  l.value = value;
  l.stamp = 1.5;
  return l;
}

inline InlineSegment hopperSegment(std::uint32_t length = 4) {
  InlineSegment s;
  s.env = "hopper";
  s.length = length;
  s.state_dim = 11;
  s.action_dim = 3;
  s.states.assign(length * 11, 0.25f);
  s.actions.assign(length * 3, -0.5f);
  return s;
}

inline std::string fixturePath(const std::string& name) {
  return std::string(PREC_TEST_ROOT) + "/test/fixtures/" + name;
}

}  // namespace prec::data::testing
