#include "nn/serialize.h"

#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>

namespace prec::nn {

namespace {
constexpr char kMagic[8] = {'P', 'R', 'E', 'C', 'B', 'I', 'N', '\n'};

std::string hex(std::uint64_t v) {
  std::ostringstream out;
  out << "0x" << std::hex << v;
  return out.str();
}

template <typename T>
T readAt(const std::string& image, std::size_t pos) {
  T v;
  std::memcpy(&v, image.data() + pos, sizeof(T));
  return v;
}
}  // namespace

std::uint64_t fnv1a64(const char* data, std::size_t size) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (std::size_t i = 0; i < size; ++i) {
    h ^= static_cast<unsigned char>(data[i]);
    h *= 0x100000001b3ULL;
  }
  return h;
}

void ByteReader::raw(void* out, std::size_t size, const char* what) {
  if (size > remaining())
    throw Error(msg(source_, ": truncated payload while reading ", what, " (needs ", size,
                    " bytes, ", remaining(), " left)"));
  std::memcpy(out, bytes_.data() + pos_, size);
  pos_ += size;
}

std::string ByteReader::str(const char* what) {
  const auto n = pod<std::uint64_t>(what);
  if (n > remaining())
    throw Error(msg(source_, ": truncated payload while reading ", what, " (string of ", n,
                    " bytes, ", remaining(), " left)"));
  std::string s = bytes_.substr(pos_, n);
  pos_ += n;
  return s;
}

void ByteReader::expectEnd() const {
  if (remaining() != 0)
    throw Error(msg(source_, ": ", remaining(), " unexpected trailing payload bytes"));
}

std::string makeImage(const std::string& kind, const ByteWriter& payload) {
  ByteWriter out;
  out.raw(kMagic, sizeof kMagic);
  out.pod<std::uint32_t>(kFormatVersion);
  out.pod<std::uint32_t>(static_cast<std::uint32_t>(kind.size()));
  out.raw(kind.data(), kind.size());
  out.pod<std::uint64_t>(payload.bytes().size());
  out.raw(payload.bytes().data(), payload.bytes().size());
  out.pod<std::uint64_t>(fnv1a64(out.bytes().data(), out.bytes().size()));
  return out.bytes();
}

ByteReader parseImage(const std::string& image, const std::string& kind,
                      const std::string& source) {
  const std::size_t fixed = sizeof kMagic + 4 + 4;
  if (image.size() < fixed)
    throw Error(
        msg(source, ": truncated: ", image.size(), " bytes, the header alone needs ", fixed));
  if (std::memcmp(image.data(), kMagic, sizeof kMagic) != 0)
    throw Error(msg(source, ": not a PREC binary file (bad magic)"));
  const auto version = readAt<std::uint32_t>(image, 8);
  if (version != kFormatVersion)
    throw Error(msg(source, ": format version ", version, " is not supported (this build reads ",
                    kFormatVersion, ")"));
  const auto kindLen = readAt<std::uint32_t>(image, 12);
  const std::size_t header = fixed + kindLen + 8;
  if (kindLen > 256 || image.size() < header)
    throw Error(msg(source, ": truncated or corrupt header (kind length ", kindLen, ", file ",
                    image.size(), " bytes)"));
  const std::string stored = image.substr(fixed, kindLen);
  const auto payloadSize = readAt<std::uint64_t>(image, fixed + kindLen);
  if (payloadSize > image.size() || image.size() - header < payloadSize + 8)
    throw Error(msg(source, ": truncated: header declares a payload of ", payloadSize,
                    " bytes plus an 8-byte checksum, but only ", image.size() - header,
                    " bytes follow"));
  if (image.size() - header > payloadSize + 8)
    throw Error(msg(source, ": ", image.size() - header - payloadSize - 8,
                    " unexpected bytes after the checksum"));
  const std::size_t body = header + payloadSize;
  const auto storedSum = readAt<std::uint64_t>(image, body);
  const auto sum = fnv1a64(image.data(), body);
  if (storedSum != sum)
    throw Error(msg(source, ": checksum mismatch (stored ", hex(storedSum), ", computed ", hex(sum),
                    "): the file is corrupt"));
  if (stored != kind) throw Error(msg(source, ": holds a '", stored, "', expected a '", kind, "'"));
  return ByteReader(image.substr(header, payloadSize), source);
}

void saveFile(const std::string& path, const std::string& kind, const ByteWriter& payload) {
  const std::string image = makeImage(kind, payload);
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw Error(msg(path, ": cannot open '", tmp, "' for writing"));
    out.write(image.data(), static_cast<std::streamsize>(image.size()));
    if (!out.flush()) throw Error(msg(path, ": write failed"));
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0)
    throw Error(msg(path, ": cannot rename '", tmp, "' into place"));
}

ByteReader loadFile(const std::string& path, const std::string& kind) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(msg(path, ": cannot open for reading"));
  std::ostringstream buf;
  buf << in.rdbuf();
  return parseImage(buf.str(), kind, path);
}

}  // namespace prec::nn
