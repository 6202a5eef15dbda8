#pragma once
// Versioned binary files with a checksum, for networks and anything built on them (the SPR
// encoder, reward heads, policy weights). Layout, little-endian:
//   "PRECBIN\n" | u32 format version | u32 kind length | kind | u64 payload size | payload |
//   u64 FNV-1a-64 checksum of every byte before it
// A reader checks magic, version, kind, sizes and checksum, and names the file and the
// problem ("truncated", "checksum mismatch") in the prec::Error it throws.
#include <cstdint>
#include <string>
#include <type_traits>

#include "util/error.h"

namespace prec::nn {

constexpr std::uint32_t kFormatVersion = 1;

std::uint64_t fnv1a64(const char* data, std::size_t size);

// Appends plain values to a byte buffer (the payload).
class ByteWriter {
 public:
  template <typename T>
  void pod(const T& value) {
    static_assert(std::is_trivially_copyable_v<T>, "pod() takes plain values");
    bytes_.append(reinterpret_cast<const char*>(&value), sizeof(T));
  }
  void raw(const void* data, std::size_t size) {
    bytes_.append(static_cast<const char*>(data), size);
  }
  void str(const std::string& s) {
    pod<std::uint64_t>(s.size());
    bytes_.append(s);
  }
  const std::string& bytes() const { return bytes_; }

 private:
  std::string bytes_;
};

// Reads values back; every read names what it reads so a short payload gives a useful error.
class ByteReader {
 public:
  ByteReader(std::string bytes, std::string source)
      : bytes_(std::move(bytes)), source_(std::move(source)) {}
  template <typename T>
  T pod(const char* what) {
    T value;
    raw(&value, sizeof(T), what);
    return value;
  }
  void raw(void* out, std::size_t size, const char* what);
  std::string str(const char* what);
  std::size_t remaining() const { return bytes_.size() - pos_; }
  const std::string& source() const { return source_; }
  // Throws unless every byte was consumed (a longer payload means a format mismatch).
  void expectEnd() const;

 private:
  std::string bytes_;
  std::string source_;
  std::size_t pos_ = 0;
};

// Writes header + payload + checksum to `path` atomically (temp file, then rename), so a
// crash never leaves a half-written file under the real name.
void saveFile(const std::string& path, const std::string& kind, const ByteWriter& payload);
// Reads and verifies a file written by saveFile; `kind` must match.
ByteReader loadFile(const std::string& path, const std::string& kind);
// The same checks on an in-memory image (the bytes of a whole file), e.g. from a message.
ByteReader parseImage(const std::string& image, const std::string& kind, const std::string& source);
std::string makeImage(const std::string& kind, const ByteWriter& payload);

// save/load for any T with `void write(ByteWriter&) const` and `static T read(ByteReader&)`.
template <typename T>
void saveObject(const T& object, const std::string& path, const std::string& kind) {
  ByteWriter out;
  object.write(out);
  saveFile(path, kind, out);
}
template <typename T>
T loadObject(const std::string& path, const std::string& kind) {
  ByteReader in = loadFile(path, kind);
  T object = T::read(in);
  in.expectEnd();
  return object;
}

}  // namespace prec::nn
