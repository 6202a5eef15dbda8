#pragma once
// Tests: the message of the prec::Error that f throws, "" when it throws none.
#include <functional>
#include <string>

#include "util/error.h"

namespace prec {

inline std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

}  // namespace prec
