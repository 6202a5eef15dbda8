#pragma once
// The one exception type of the core. Messages name the field and the value, e.g.
// "label 17: value 0.7 is not one of 0, 0.5, 1" — never just "invalid input".
#include <sstream>
#include <stdexcept>
#include <string>

namespace prec {

class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& what) : std::runtime_error(what) {}
};

// A long job stopped on request (a cancel flag); what it checkpointed stays valid.
class Cancelled : public Error {
 public:
  explicit Cancelled(const std::string& what) : Error(what) {}
};

// Builds a message from streamable parts: throw Error(msg("field ", name, ": ", value)).
template <typename... Parts>
std::string msg(const Parts&... parts) {
  std::ostringstream out;
  (out << ... << parts);
  return out.str();
}

}  // namespace prec
