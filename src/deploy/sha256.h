#pragma once
// SHA-256 (libsodium crypto_hash_sha256) as 64 lowercase hex characters.
#include <string>

namespace prec::deploy {

std::string sha256Hex(const std::string& bytes);

// Streams the file in chunks (policies can be large). Throws prec::Error naming the file when it
// cannot be opened or read.
std::string sha256FileHex(const std::string& path);

// True for 64 lowercase hex characters: the form every sha256 in a manifest must have.
bool isSha256Hex(const std::string& text);

}  // namespace prec::deploy
