#include "data/h5file.h"

#include <hdf5.h>

#include <algorithm>
#include <mutex>
#include <type_traits>

#include "util/error.h"

namespace prec::data {

namespace {

static_assert(std::is_same<hid_t, std::int64_t>::value, "hid_t is int64_t since HDF5 1.10");

// HDF5 prints its error stack to stderr by default; we turn that into exception text.
void silenceHdf5() {
  static std::once_flag once;
  std::call_once(once, [] { H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); });
}

herr_t lastError(unsigned, const H5E_error2_t* err, void* out) {
  // The walk goes from the innermost frame outwards; the first one says most.
  auto* text = static_cast<std::string*>(out);
  if (text->empty() && err->desc) *text = err->desc;
  return 0;
}

// The innermost message of HDF5's current error stack, e.g. "truncated file: eof = 800...".
std::string hdf5Reason() {
  std::string text;
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_UPWARD, lastError, &text);
  H5Eclear2(H5E_DEFAULT);
  return text.empty() ? "" : " (HDF5: " + text + ")";
}

// Closes a handle with the right H5*close when it goes out of scope.
class Handle {
 public:
  Handle(hid_t id, herr_t (*close)(hid_t)) : id_(id), close_(close) {}
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  ~Handle() {
    if (id_ >= 0) close_(id_);
  }
  hid_t get() const { return id_; }
  bool ok() const { return id_ >= 0; }

 private:
  hid_t id_;
  herr_t (*close_)(hid_t);
};

template <typename T>
hid_t nativeType() {
  if constexpr (std::is_same<T, float>::value) return H5T_NATIVE_FLOAT;
  if constexpr (std::is_same<T, double>::value) return H5T_NATIVE_DOUBLE;
  if constexpr (std::is_same<T, std::int32_t>::value) return H5T_NATIVE_INT32;
  if constexpr (std::is_same<T, std::int64_t>::value) return H5T_NATIVE_INT64;
  if constexpr (std::is_same<T, std::uint8_t>::value) return H5T_NATIVE_UINT8;
  if constexpr (std::is_same<T, std::uint64_t>::value) return H5T_NATIVE_UINT64;
}

template <typename T>
const char* typeName() {
  if constexpr (std::is_floating_point<T>::value) return "floating-point";
  return "integer";
}

std::vector<std::string> splitKey(const std::string& key) {
  std::vector<std::string> parts;
  std::string cur;
  for (char c : key) {
    if (c == '/') {
      if (!cur.empty()) parts.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  if (!cur.empty()) parts.push_back(cur);
  return parts;
}

hid_t variableString() {
  hid_t t = H5Tcopy(H5T_C_S1);
  H5Tset_size(t, H5T_VARIABLE);
  H5Tset_cset(t, H5T_CSET_UTF8);
  return t;
}

}  // namespace

H5File H5File::openRead(const std::string& path) {
  silenceHdf5();
  hid_t id = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (id < 0)
    throw Error(msg(path, ": cannot open as HDF5 (missing, truncated or not HDF5)", hdf5Reason()));
  return H5File(path, id);
}

H5File H5File::openReadWrite(const std::string& path) {
  silenceHdf5();
  hid_t id = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  if (id < 0) throw Error(msg(path, ": cannot open HDF5 file for writing", hdf5Reason()));
  return H5File(path, id);
}

H5File H5File::create(const std::string& path) {
  silenceHdf5();
  hid_t id = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  if (id < 0) throw Error(msg(path, ": cannot create HDF5 file", hdf5Reason()));
  return H5File(path, id);
}

H5File::H5File(H5File&& other) noexcept : path_(std::move(other.path_)), id_(other.id_) {
  other.id_ = -1;
}

H5File& H5File::operator=(H5File&& other) noexcept {
  if (this != &other) {
    if (id_ >= 0) H5Fclose(id_);
    path_ = std::move(other.path_);
    id_ = other.id_;
    other.id_ = -1;
  }
  return *this;
}

H5File::~H5File() {
  if (id_ >= 0) H5Fclose(id_);
}

std::string H5File::where(const std::string& key) const {
  return msg(path_, ": key '", key, "'");
}

bool H5File::exists(const std::string& key) const {
  std::string prefix;
  for (const auto& part : splitKey(key)) {
    prefix += "/" + part;
    htri_t e = H5Lexists(id_, prefix.c_str(), H5P_DEFAULT);
    if (e <= 0) {
      H5Eclear2(H5E_DEFAULT);
      return false;
    }
  }
  return true;
}

bool H5File::isGroup(const std::string& key) const {
  if (key != "/" && !exists(key)) return false;
  H5O_info_t info;
  if (H5Oget_info_by_name(id_, key.c_str(), &info, H5P_DEFAULT) < 0) {
    H5Eclear2(H5E_DEFAULT);
    return false;
  }
  return info.type == H5O_TYPE_GROUP;
}

std::vector<std::string> H5File::children(const std::string& group) const {
  if (!isGroup(group)) throw Error(msg(where(group), " is not a group"));
  Handle g(H5Gopen2(id_, group.c_str(), H5P_DEFAULT), H5Gclose);
  if (!g.ok()) throw Error(msg(where(group), ": cannot open group", hdf5Reason()));
  H5G_info_t info;
  if (H5Gget_info(g.get(), &info) < 0)
    throw Error(msg(where(group), ": cannot list group", hdf5Reason()));
  std::vector<std::string> names;
  for (hsize_t i = 0; i < info.nlinks; ++i) {
    ssize_t n =
        H5Lget_name_by_idx(g.get(), ".", H5_INDEX_NAME, H5_ITER_INC, i, nullptr, 0, H5P_DEFAULT);
    if (n < 0) throw Error(msg(where(group), ": cannot read member ", i, hdf5Reason()));
    std::string name(static_cast<std::size_t>(n) + 1, '\0');
    H5Lget_name_by_idx(g.get(), ".", H5_INDEX_NAME, H5_ITER_INC, i, name.data(), name.size(),
                       H5P_DEFAULT);
    name.resize(static_cast<std::size_t>(n));
    names.push_back(name);
  }
  return names;
}

hid_t H5File::openObject(const std::string& key) const {
  if (key != "/" && !exists(key)) throw Error(msg(where(key), " is missing"));
  hid_t obj = H5Oopen(id_, key.c_str(), H5P_DEFAULT);
  if (obj < 0) throw Error(msg(where(key), ": cannot open", hdf5Reason()));
  return obj;
}

hid_t H5File::openDataset(const std::string& key) const {
  if (!exists(key)) throw Error(msg(where(key), " is missing"));
  hid_t ds = H5Dopen2(id_, key.c_str(), H5P_DEFAULT);
  if (ds < 0) throw Error(msg(where(key), " is not a readable dataset", hdf5Reason()));
  return ds;
}

std::vector<std::size_t> H5File::dims(const std::string& key) const {
  Handle ds(openDataset(key), H5Dclose);
  Handle space(H5Dget_space(ds.get()), H5Sclose);
  int rank = space.ok() ? H5Sget_simple_extent_ndims(space.get()) : -1;
  if (rank < 0) throw Error(msg(where(key), ": cannot read its shape", hdf5Reason()));
  std::vector<hsize_t> d(static_cast<std::size_t>(rank));
  H5Sget_simple_extent_dims(space.get(), d.data(), nullptr);
  return std::vector<std::size_t>(d.begin(), d.end());
}

void H5File::createGroup(const std::string& key) {
  std::string prefix;
  for (const auto& part : splitKey(key)) {
    prefix += "/" + part;
    if (exists(prefix)) {
      if (!isGroup(prefix)) throw Error(msg(where(prefix), " exists and is not a group"));
      continue;
    }
    Handle g(H5Gcreate2(id_, prefix.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose);
    if (!g.ok()) throw Error(msg(where(prefix), ": cannot create group", hdf5Reason()));
  }
}

void H5File::ensureParents(const std::string& key) {
  auto parts = splitKey(key);
  if (parts.empty()) throw Error(msg(path_, ": empty dataset key"));
  std::string parent;
  for (std::size_t i = 0; i + 1 < parts.size(); ++i) parent += "/" + parts[i];
  if (!parent.empty()) createGroup(parent);
  if (exists(key)) throw Error(msg(where(key), " already exists"));
}

template <typename T>
void H5File::write(const std::string& key, const std::vector<T>& values,
                   const std::vector<std::size_t>& dims, int gzip) {
  if (dims.empty() || dims.size() > 2)
    throw Error(msg(where(key), ": rank ", dims.size(), " is not 1 or 2"));
  std::size_t count = 1;
  for (auto d : dims) count *= d;
  if (count != values.size())
    throw Error(msg(where(key), ": ", values.size(), " values do not fill the shape ", dims[0],
                    dims.size() == 2 ? msg("x", dims[1]) : std::string()));
  ensureParents(key);
  std::vector<hsize_t> hd(dims.begin(), dims.end());
  Handle space(H5Screate_simple(static_cast<int>(hd.size()), hd.data(), nullptr), H5Sclose);
  Handle props(H5Pcreate(H5P_DATASET_CREATE), H5Pclose);
  if (gzip > 0 && count > 0) {
    // About 64 KiB per chunk: whole rows, so a row-range read touches few chunks.
    std::vector<hsize_t> chunk = hd;
    std::size_t rowBytes = sizeof(T) * (hd.size() == 2 ? std::max<hsize_t>(hd[1], 1) : 1);
    chunk[0] = std::clamp<hsize_t>(65536 / rowBytes, 1, hd[0]);
    H5Pset_chunk(props.get(), static_cast<int>(chunk.size()), chunk.data());
    H5Pset_shuffle(props.get());
    H5Pset_deflate(props.get(), static_cast<unsigned>(std::min(gzip, 9)));
  }
  Handle ds(H5Dcreate2(id_, key.c_str(), nativeType<T>(), space.get(), H5P_DEFAULT, props.get(),
                       H5P_DEFAULT),
            H5Dclose);
  if (!ds.ok()) throw Error(msg(where(key), ": cannot create dataset", hdf5Reason()));
  if (count > 0 &&
      H5Dwrite(ds.get(), nativeType<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()) < 0)
    throw Error(msg(where(key), ": write failed", hdf5Reason()));
}

void H5File::writeStrings(const std::string& key, const std::vector<std::string>& values) {
  ensureParents(key);
  hsize_t n = values.size();
  Handle type(variableString(), H5Tclose);
  Handle space(H5Screate_simple(1, &n, nullptr), H5Sclose);
  Handle ds(
      H5Dcreate2(id_, key.c_str(), type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
      H5Dclose);
  if (!ds.ok()) throw Error(msg(where(key), ": cannot create string dataset", hdf5Reason()));
  std::vector<const char*> ptrs;
  for (const auto& s : values) ptrs.push_back(s.c_str());
  if (n > 0 && H5Dwrite(ds.get(), type.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, ptrs.data()) < 0)
    throw Error(msg(where(key), ": write failed", hdf5Reason()));
}

template <typename T>
Array<T> H5File::read(const std::string& key, int rank) const {
  Handle ds(openDataset(key), H5Dclose);
  Handle ftype(H5Dget_type(ds.get()), H5Tclose);
  H5T_class_t cls = H5Tget_class(ftype.get());
  bool isFloat = cls == H5T_FLOAT;
  bool isInt = cls == H5T_INTEGER || cls == H5T_ENUM;
  if (std::is_floating_point<T>::value ? !isFloat : !isInt)
    throw Error(
        msg(where(key), ": stored type class ", static_cast<int>(cls), " is not ", typeName<T>()));
  Array<T> out;
  out.dims = dims(key);
  int r = static_cast<int>(out.dims.size());
  if ((rank == 0 && (r < 1 || r > 2)) || (rank != 0 && r != rank))
    throw Error(msg(where(key), ": rank ", r, ", expected ",
                    rank == 0 ? std::string("1 or 2") : std::to_string(rank)));
  std::size_t count = 1;
  for (auto d : out.dims) count *= d;
  if (count == 0) return out;
  herr_t status;
  if (cls == H5T_ENUM) {
    // h5py stores numpy bools as an int8 enum, which HDF5 will not convert to an integer:
    // read the raw members with the enum's own base type, then widen.
    Handle base(H5Tget_super(ftype.get()), H5Tclose);
    Handle mem(H5Tget_native_type(base.get(), H5T_DIR_ASCEND), H5Tclose);
    std::size_t size = H5Tget_size(mem.get());
    if (size != 1) throw Error(msg(where(key), ": enum of ", size, " bytes is not supported"));
    std::vector<std::int8_t> raw(count);
    Handle memEnum(H5Tget_native_type(ftype.get(), H5T_DIR_ASCEND), H5Tclose);
    status = H5Dread(ds.get(), memEnum.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, raw.data());
    out.values.assign(raw.begin(), raw.end());
  } else {
    out.values.resize(count);
    status = H5Dread(ds.get(), nativeType<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, out.values.data());
  }
  if (status < 0)
    throw Error(msg(where(key), ": read failed (truncated or corrupt data?)", hdf5Reason()));
  return out;
}

template <typename T>
std::vector<T> H5File::read1d(const std::string& key, long long length) const {
  Array<T> a = read<T>(key, 1);
  if (length >= 0 && a.values.size() != static_cast<std::size_t>(length))
    throw Error(msg(where(key), ": length ", a.values.size(), ", expected ", length));
  return std::move(a.values);
}

std::vector<std::string> H5File::readStrings(const std::string& key) const {
  Handle ds(openDataset(key), H5Dclose);
  Handle ftype(H5Dget_type(ds.get()), H5Tclose);
  if (H5Tget_class(ftype.get()) != H5T_STRING)
    throw Error(msg(where(key), ": not a string dataset"));
  auto d = dims(key);
  if (d.size() != 1) throw Error(msg(where(key), ": rank ", d.size(), ", expected 1"));
  std::vector<std::string> out(d[0]);
  if (d[0] == 0) return out;
  Handle space(H5Dget_space(ds.get()), H5Sclose);
  if (H5Tis_variable_str(ftype.get()) > 0) {
    Handle type(variableString(), H5Tclose);
    std::vector<char*> ptrs(d[0], nullptr);
    if (H5Dread(ds.get(), type.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, ptrs.data()) < 0)
      throw Error(msg(where(key), ": read failed", hdf5Reason()));
    for (std::size_t i = 0; i < ptrs.size(); ++i) out[i] = ptrs[i] ? ptrs[i] : "";
    H5Dvlen_reclaim(type.get(), space.get(), H5P_DEFAULT, ptrs.data());
  } else {
    std::size_t size = H5Tget_size(ftype.get());
    std::vector<char> raw(size * d[0]);
    if (H5Dread(ds.get(), ftype.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, raw.data()) < 0)
      throw Error(msg(where(key), ": read failed", hdf5Reason()));
    for (std::size_t i = 0; i < d[0]; ++i) {
      std::string s(raw.data() + i * size, size);
      out[i] = s.substr(0, s.find('\0'));
    }
  }
  return out;
}

bool H5File::hasAttr(const std::string& object, const std::string& name) const {
  if (object != "/" && !exists(object)) return false;
  htri_t e = H5Aexists_by_name(id_, object.c_str(), name.c_str(), H5P_DEFAULT);
  H5Eclear2(H5E_DEFAULT);
  return e > 0;
}

hid_t H5File::openAttr(const std::string& object, const std::string& name, hid_t* obj) const {
  if (!hasAttr(object, name))
    throw Error(msg(path_, ": attribute '", name, "' of '", object, "' is missing"));
  *obj = openObject(object);
  hid_t a = H5Aopen(*obj, name.c_str(), H5P_DEFAULT);
  if (a < 0) {
    H5Oclose(*obj);
    throw Error(msg(path_, ": cannot open attribute '", name, "'", hdf5Reason()));
  }
  return a;
}

void H5File::writeAttr(const std::string& object, const std::string& name, hid_t type,
                       const void* value) {
  if (object != "/" && !exists(object)) createGroup(object);
  Handle obj(openObject(object), H5Oclose);
  if (H5Aexists(obj.get(), name.c_str()) > 0) H5Adelete(obj.get(), name.c_str());
  Handle space(H5Screate(H5S_SCALAR), H5Sclose);
  Handle a(H5Acreate2(obj.get(), name.c_str(), type, space.get(), H5P_DEFAULT, H5P_DEFAULT),
           H5Aclose);
  if (!a.ok() || H5Awrite(a.get(), type, value) < 0)
    throw Error(
        msg(path_, ": cannot write attribute '", name, "' of '", object, "'", hdf5Reason()));
}

void H5File::setAttr(const std::string& object, const std::string& name, const std::string& value) {
  Handle type(variableString(), H5Tclose);
  const char* p = value.c_str();
  writeAttr(object, name, type.get(), &p);
}

void H5File::setAttr(const std::string& object, const std::string& name, std::int64_t value) {
  writeAttr(object, name, H5T_NATIVE_INT64, &value);
}

void H5File::setAttr(const std::string& object, const std::string& name, std::uint64_t value) {
  writeAttr(object, name, H5T_NATIVE_UINT64, &value);
}

void H5File::setAttr(const std::string& object, const std::string& name, double value) {
  writeAttr(object, name, H5T_NATIVE_DOUBLE, &value);
}

std::string H5File::attrString(const std::string& object, const std::string& name) const {
  hid_t objId;
  Handle a(openAttr(object, name, &objId), H5Aclose);
  Handle obj(objId, H5Oclose);
  Handle ftype(H5Aget_type(a.get()), H5Tclose);
  if (H5Tget_class(ftype.get()) != H5T_STRING)
    throw Error(msg(path_, ": attribute '", name, "' of '", object, "' is not a string"));
  if (H5Tis_variable_str(ftype.get()) > 0) {
    Handle type(variableString(), H5Tclose);
    char* p = nullptr;
    if (H5Aread(a.get(), type.get(), &p) < 0)
      throw Error(msg(path_, ": cannot read attribute '", name, "'", hdf5Reason()));
    std::string s = p ? p : "";
    H5free_memory(p);
    return s;
  }
  std::vector<char> raw(H5Tget_size(ftype.get()) + 1, '\0');
  if (H5Aread(a.get(), ftype.get(), raw.data()) < 0)
    throw Error(msg(path_, ": cannot read attribute '", name, "'", hdf5Reason()));
  return std::string(raw.data());
}

namespace {
template <typename T>
T readNumericAttr(hid_t a, const std::string& what, bool wantFloat) {
  Handle ftype(H5Aget_type(a), H5Tclose);
  H5T_class_t cls = H5Tget_class(ftype.get());
  bool ok = wantFloat ? (cls == H5T_FLOAT || cls == H5T_INTEGER) : cls == H5T_INTEGER;
  if (!ok) throw Error(msg(what, " has type class ", static_cast<int>(cls), ", not numeric"));
  Handle space(H5Aget_space(a), H5Sclose);
  if (H5Sget_simple_extent_npoints(space.get()) != 1) throw Error(msg(what, " is not a scalar"));
  T v{};
  if (H5Aread(a, nativeType<T>(), &v) < 0) throw Error(msg(what, ": read failed", hdf5Reason()));
  return v;
}
}  // namespace

std::int64_t H5File::attrInt(const std::string& object, const std::string& name) const {
  hid_t objId;
  Handle a(openAttr(object, name, &objId), H5Aclose);
  Handle obj(objId, H5Oclose);
  return readNumericAttr<std::int64_t>(a.get(), msg(path_, ": attribute '", name, "'"), false);
}

std::uint64_t H5File::attrUint(const std::string& object, const std::string& name) const {
  hid_t objId;
  Handle a(openAttr(object, name, &objId), H5Aclose);
  Handle obj(objId, H5Oclose);
  return readNumericAttr<std::uint64_t>(a.get(), msg(path_, ": attribute '", name, "'"), false);
}

double H5File::attrDouble(const std::string& object, const std::string& name) const {
  hid_t objId;
  Handle a(openAttr(object, name, &objId), H5Aclose);
  Handle obj(objId, H5Oclose);
  return readNumericAttr<double>(a.get(), msg(path_, ": attribute '", name, "'"), true);
}

#define PREC_H5_INSTANTIATE(T)                                              \
  template void H5File::write<T>(const std::string&, const std::vector<T>&, \
                                 const std::vector<std::size_t>&, int);     \
  template Array<T> H5File::read<T>(const std::string&, int) const;         \
  template std::vector<T> H5File::read1d<T>(const std::string&, long long) const;
PREC_H5_INSTANTIATE(float)
PREC_H5_INSTANTIATE(double)
PREC_H5_INSTANTIATE(std::int32_t)
PREC_H5_INSTANTIATE(std::int64_t)
PREC_H5_INSTANTIATE(std::uint8_t)
#undef PREC_H5_INSTANTIATE

}  // namespace prec::data
