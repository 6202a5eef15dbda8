#include "deploy/sodium_init.h"

#include <sodium.h>

#include "util/error.h"

namespace prec::deploy {

void ensureSodium() {
  // A function-local static runs sodium_init exactly once, thread-safely.
  static const int status = sodium_init();
  if (status < 0) throw Error("libsodium: sodium_init failed (no randomness source?)");
}

}  // namespace prec::deploy
