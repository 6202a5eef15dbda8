#pragma once
// A thin RAII wrapper over the HDF5 C API, for every HDF5 file of the project (pools, labels,
// D4RL/Minari imports). Keys are slash paths ("episodes/start"); writes create the
// intermediate groups. Every failure (missing key, wrong rank or type class, truncated or
// corrupt file) throws prec::Error naming the file and the key; HDF5's own error printing is
// silenced and its innermost message is appended to ours instead.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace prec::data {

// A dense row-major array read from a dataset: dims.size() is the rank.
template <typename T>
struct Array {
  std::vector<T> values;
  std::vector<std::size_t> dims;
  std::size_t rows() const { return dims.empty() ? 0 : dims[0]; }
  std::size_t cols() const { return dims.size() < 2 ? 1 : dims[1]; }
};

class H5File {
 public:
  static H5File openRead(const std::string& path);
  static H5File openReadWrite(const std::string& path);
  static H5File create(const std::string& path);  // truncates an existing file

  H5File(H5File&& other) noexcept;
  H5File& operator=(H5File&& other) noexcept;
  H5File(const H5File&) = delete;
  H5File& operator=(const H5File&) = delete;
  ~H5File();

  const std::string& path() const { return path_; }
  // True when the dataset or group exists (each path component is checked in turn).
  bool exists(const std::string& key) const;
  bool isGroup(const std::string& key) const;
  // Names of the members of a group, sorted as HDF5 lists them (by name).
  std::vector<std::string> children(const std::string& group) const;
  std::vector<std::size_t> dims(const std::string& key) const;
  void createGroup(const std::string& key);

  // T is one of float, double, int32_t, int64_t, uint8_t. dims has 1 or 2 entries whose
  // product is values.size(). gzip > 0 writes a shuffled, gzip-chunked dataset.
  template <typename T>
  void write(const std::string& key, const std::vector<T>& values,
             const std::vector<std::size_t>& dims, int gzip = 4);
  template <typename T>
  void write(const std::string& key, const std::vector<T>& values, int gzip = 4) {
    write(key, values, {values.size()}, gzip);
  }
  void writeStrings(const std::string& key, const std::vector<std::string>& values);

  // Reads a dataset of rank `rank` (1 or 2; 0 accepts either). Floats read as float or double,
  // integers (and h5py's enum bools) as any integer type, HDF5 converting; a float dataset
  // read as an integer (or the reverse) is a type error.
  template <typename T>
  Array<T> read(const std::string& key, int rank = 0) const;
  // A rank-1 read whose length must be `length` (or anything when length < 0).
  template <typename T>
  std::vector<T> read1d(const std::string& key, long long length = -1) const;
  std::vector<std::string> readStrings(const std::string& key) const;

  // Attributes on a group or dataset ("/" is the root). Setting replaces an existing one.
  bool hasAttr(const std::string& object, const std::string& name) const;
  void setAttr(const std::string& object, const std::string& name, const std::string& value);
  void setAttr(const std::string& object, const std::string& name, const char* value) {
    setAttr(object, name, std::string(value));
  }
  void setAttr(const std::string& object, const std::string& name, std::int64_t value);
  void setAttr(const std::string& object, const std::string& name, std::uint64_t value);
  void setAttr(const std::string& object, const std::string& name, double value);
  std::string attrString(const std::string& object, const std::string& name) const;
  std::int64_t attrInt(const std::string& object, const std::string& name) const;
  std::uint64_t attrUint(const std::string& object, const std::string& name) const;
  double attrDouble(const std::string& object, const std::string& name) const;

 private:
  H5File(std::string path, std::int64_t id) : path_(std::move(path)), id_(id) {}
  std::string where(const std::string& key) const;  // "file.h5: key 'a/b'"
  std::int64_t openObject(const std::string& key) const;
  std::int64_t openDataset(const std::string& key) const;
  void ensureParents(const std::string& key);
  std::int64_t openAttr(const std::string& object, const std::string& name,
                        std::int64_t* obj) const;
  void writeAttr(const std::string& object, const std::string& name, std::int64_t type,
                 const void* value);

  std::string path_;
  std::int64_t id_ = -1;  // hid_t
};

}  // namespace prec::data
