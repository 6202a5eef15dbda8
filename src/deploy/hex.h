#pragma once
// Lowercase hexadecimal, the one text form of hashes, keys and signatures in a bundle.
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

namespace prec::deploy {

std::string toHex(const unsigned char* bytes, std::size_t size);
std::string toHex(const std::vector<unsigned char>& bytes);

// Strict: only the characters 0-9 a-f, an even count. Anything else (upper case, spaces,
// separators) gives nullopt, so one text has exactly one reading.
std::optional<std::vector<unsigned char>> fromHex(const std::string& text);

}  // namespace prec::deploy
