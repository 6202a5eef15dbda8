#pragma once
// libsodium must be initialised once per process before its first use; every deploy function
// that calls libsodium goes through this.

namespace prec::deploy {

// Throws prec::Error when libsodium cannot initialise (no system randomness source).
void ensureSodium();

}  // namespace prec::deploy
