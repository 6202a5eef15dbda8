#include "deploy/hex.h"

#include <sodium.h>

#include "deploy/sodium_init.h"

namespace prec::deploy {

std::string toHex(const unsigned char* bytes, std::size_t size) {
  ensureSodium();
  std::string out(size * 2 + 1, '\0');
  sodium_bin2hex(out.data(), out.size(), bytes, size);  // lowercase, constant time
  out.resize(size * 2);
  return out;
}

std::string toHex(const std::vector<unsigned char>& bytes) {
  return toHex(bytes.data(), bytes.size());
}

std::optional<std::vector<unsigned char>> fromHex(const std::string& text) {
  ensureSodium();
  if (text.size() % 2 != 0) return std::nullopt;
  for (const char c : text)
    if (!((c >= '0' && c <= '9') || (c >= 'a' && c <= 'f'))) return std::nullopt;
  std::vector<unsigned char> out(text.size() / 2);
  std::size_t written = 0;
  if (sodium_hex2bin(out.data(), out.size(), text.data(), text.size(), nullptr, &written,
                     nullptr) != 0 ||
      written != out.size())
    return std::nullopt;
  return out;
}

}  // namespace prec::deploy
