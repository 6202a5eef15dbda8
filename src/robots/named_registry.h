#pragma once
// The table both halves of the robot registry keep: name -> entry, each call under a mutex.
// Entries never move (std::map nodes), so find() may hand out pointers that stay valid.
#include <map>
#include <mutex>
#include <string>
#include <utility>

namespace prec::robots {

template <typename T>
class NamedRegistry {
 public:
  // False when the name is taken (the entry is then dropped).
  bool add(const std::string& name, T entry) {
    std::lock_guard<std::mutex> lock(mutex_);
    return entries_.emplace(name, std::move(entry)).second;
  }
  // Null when there is no such entry.
  const T* find(const std::string& name) const {
    std::lock_guard<std::mutex> lock(mutex_);
    const auto it = entries_.find(name);
    return it == entries_.end() ? nullptr : &it->second;
  }
  // fn(entry) for every entry, in name order.
  template <typename Fn>
  void forEach(Fn fn) const {
    std::lock_guard<std::mutex> lock(mutex_);
    for (const auto& entry : entries_) fn(entry.second);
  }

 private:
  mutable std::mutex mutex_;
  std::map<std::string, T> entries_;
};

}  // namespace prec::robots
