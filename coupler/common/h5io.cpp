#include "h5io.hpp"

#include "error.hpp"

#include <cerrno>
#include <cstring>
#include <mutex>

namespace mush::h5 {

void Handle::reset() {
    if (id_ < 0)
        return;
    switch (H5Iget_type(id_)) {
    case H5I_FILE: H5Fclose(id_); break;
    case H5I_GROUP: H5Gclose(id_); break;
    case H5I_DATASET: H5Dclose(id_); break;
    case H5I_DATASPACE: H5Sclose(id_); break;
    case H5I_DATATYPE: H5Tclose(id_); break;
    case H5I_ATTR: H5Aclose(id_); break;
    case H5I_GENPROP_LST: H5Pclose(id_); break;
    default: break;
    }
    id_ = H5I_INVALID_HID;
}

void quiet() {
    static std::once_flag once;
    std::call_once(once, [] {
        // A file whose close failed (disk full) stays in HDF5's tables half torn down, and the
        // library's own exit handler then closes it again and dies of SIGSEGV after the clear
        // error was printed. Every file is closed by its Handle, so that handler has nothing
        // to do; without it a failed close ends with the error and its exit status.
        H5dont_atexit();
        H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
    });
}

std::string file_name(hid_t loc) {
    char buf[4096];
    ssize_t n = H5Fget_name(loc, buf, sizeof buf);
    return n > 0 ? std::string(buf, static_cast<size_t>(n)) : std::string("<memory>");
}

Handle create_file(const std::filesystem::path& path) {
    quiet();
    hid_t f = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
    if (f < 0)
        throw RuntimeFailure("cannot create HDF5 file '" + path.string() + "'");
    return Handle(f);
}

void close_written(Handle& file, const std::filesystem::path& final_path) {
    quiet();
    if (!file.valid())
        return;
    const hid_t id = file.release(); // closed here either way: a failed close is not retried
    errno = 0;
    const bool flushed = H5Fflush(id, H5F_SCOPE_GLOBAL) >= 0;
    const int flush_errno = errno;
    errno = 0;
    const bool closed = H5Fclose(id) >= 0;
    const int err = flush_errno != 0 ? flush_errno : errno;
    if (!flushed || !closed)
        throw RuntimeFailure("cannot write '" + final_path.string() + "': " +
                             (err != 0 ? std::strerror(err) : "HDF5 could not flush the file"));
}

Handle open_file(const std::filesystem::path& path) {
    quiet();
    if (H5Fis_hdf5(path.c_str()) <= 0)
        throw InputError("'" + path.string() + "' is not a readable HDF5 file");
    hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    if (f < 0)
        throw InputError("cannot open HDF5 file '" + path.string() + "'");
    return Handle(f);
}

namespace {
// Calls `visit` with each leading part of a slash-separated path ("a", "a/b", "a/b/c") until
// it returns false; returns whether every part was visited.
template <typename F>
bool for_each_prefix(const std::string& path, F visit) {
    std::string partial;
    size_t pos = 0;
    while (pos <= path.size()) {
        size_t next = path.find('/', pos);
        if (next == std::string::npos)
            next = path.size();
        std::string part = path.substr(pos, next - pos);
        if (!part.empty()) {
            partial += (partial.empty() ? "" : "/") + part;
            if (!visit(partial))
                return false;
        }
        pos = next + 1;
    }
    return true;
}
} // namespace

bool exists(hid_t loc, const std::string& path) {
    quiet();
    // Part by part: H5Lexists fails on a missing intermediate group.
    return for_each_prefix(
        path, [&](const std::string& p) { return H5Lexists(loc, p.c_str(), H5P_DEFAULT) > 0; });
}

Handle open_or_create_group(hid_t loc, const std::string& path) {
    quiet();
    for_each_prefix(path, [&](const std::string& p) {
        if (H5Lexists(loc, p.c_str(), H5P_DEFAULT) <= 0) {
            hid_t g = H5Gcreate2(loc, p.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
            if (g < 0)
                throw RuntimeFailure("cannot create HDF5 group '" + p + "' in '" + file_name(loc) +
                                     "'");
            H5Gclose(g);
        }
        return true;
    });
    hid_t g = H5Gopen2(loc, path.c_str(), H5P_DEFAULT);
    if (g < 0)
        throw RuntimeFailure("cannot open HDF5 group '" + path + "'");
    return Handle(g);
}

Handle open_group(hid_t loc, const std::string& path) {
    quiet();
    if (!exists(loc, path))
        throw InputError("HDF5 file '" + file_name(loc) + "' has no group '" + path + "'");
    hid_t g = H5Gopen2(loc, path.c_str(), H5P_DEFAULT);
    if (g < 0)
        throw InputError("cannot open group '" + path + "' in '" + file_name(loc) + "'");
    return Handle(g);
}

template <typename T>
void write(hid_t loc, const std::string& name, const T* data, const std::vector<hsize_t>& shape,
           const std::string& units) {
    quiet();
    Handle space(H5Screate_simple(static_cast<int>(shape.size()), shape.data(), nullptr));
    if (shape.empty())
        space = Handle(H5Screate(H5S_SCALAR));
    Handle ds(H5Dcreate2(loc, name.c_str(), Type<T>::native(), space, H5P_DEFAULT, H5P_DEFAULT,
                         H5P_DEFAULT));
    if (!ds.valid())
        throw RuntimeFailure("cannot create dataset '" + name + "' in '" + file_name(loc) + "'");
    hsize_t n = 1;
    for (auto s : shape)
        n *= s;
    if (n > 0 && H5Dwrite(ds, Type<T>::native(), H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0)
        throw RuntimeFailure("cannot write dataset '" + name + "' in '" + file_name(loc) +
                             "' (disk full?)");
    attr(ds, "units", units.empty() ? std::string("1") : units);
}

template <typename T>
std::vector<T> read(hid_t loc, const std::string& name, std::vector<hsize_t>* shape_out,
                    int expected_rank) {
    quiet();
    if (!exists(loc, name))
        throw InputError("HDF5 file '" + file_name(loc) + "' has no dataset '" + name + "'");
    Handle ds(H5Dopen2(loc, name.c_str(), H5P_DEFAULT));
    if (!ds.valid())
        throw InputError("cannot open dataset '" + name + "' in '" + file_name(loc) + "'");
    Handle space(H5Dget_space(ds));
    int rank = H5Sget_simple_extent_ndims(space);
    if (rank < 0)
        throw InputError("dataset '" + name + "' has an unreadable shape");
    if (expected_rank >= 0 && rank != expected_rank)
        throw InputError("dataset '" + name + "' in '" + file_name(loc) + "' has rank " +
                         std::to_string(rank) + ", expected " + std::to_string(expected_rank));
    std::vector<hsize_t> shape(static_cast<size_t>(rank));
    H5Sget_simple_extent_dims(space, shape.data(), nullptr);
    hsize_t n = 1;
    for (auto s : shape)
        n *= s;
    if (n > (hsize_t(1) << 34))
        throw InputError("dataset '" + name + "' is implausibly large");
    // A damaged or hostile file can declare a huge dataset that stores nothing (chunks never
    // written): refuse it before allocating. mush writes contiguous, uncompressed data, so the
    // stored bytes cover the declared size; a compressed file of others is allowed 64:1.
    const hsize_t stored = H5Dget_storage_size(ds);
    if (n * sizeof(T) > (hsize_t(1) << 20) && n * sizeof(T) / 64 > stored)
        throw InputError("dataset '" + name + "' in '" + file_name(loc) + "' declares " +
                         std::to_string(n) + " elements but stores only " + std::to_string(stored) +
                         " bytes (damaged or truncated file)");
    Handle ftype(H5Dget_type(ds));
    H5T_class_t cls = H5Tget_class(ftype);
    bool want_float = std::is_floating_point_v<T>;
    if ((cls == H5T_FLOAT) != want_float || (cls != H5T_FLOAT && cls != H5T_INTEGER))
        throw InputError("dataset '" + name + "' in '" + file_name(loc) +
                         "' has the wrong type; expected " + Type<T>::name);
    std::vector<T> out(n);
    if (n > 0 && H5Dread(ds, Type<T>::native(), H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()) < 0)
        throw InputError("cannot read dataset '" + name + "' in '" + file_name(loc) + "'");
    if (shape_out)
        *shape_out = shape;
    return out;
}

#define MUSH_H5_INSTANTIATE(T)                                                                     \
    template void write<T>(hid_t, const std::string&, const T*, const std::vector<hsize_t>&,       \
                           const std::string&);                                                    \
    template std::vector<T> read<T>(hid_t, const std::string&, std::vector<hsize_t>*, int);
MUSH_H5_INSTANTIATE(double)
MUSH_H5_INSTANTIATE(float)
MUSH_H5_INSTANTIATE(int64_t)
MUSH_H5_INSTANTIATE(int32_t)
MUSH_H5_INSTANTIATE(uint8_t)
MUSH_H5_INSTANTIATE(uint16_t)
#undef MUSH_H5_INSTANTIATE

namespace {
template <typename T>
void scalar_attr(hid_t obj, const std::string& name, hid_t type, const T& v) {
    quiet();
    if (H5Aexists(obj, name.c_str()) > 0)
        H5Adelete(obj, name.c_str());
    Handle space(H5Screate(H5S_SCALAR));
    Handle a(H5Acreate2(obj, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT));
    if (!a.valid() || H5Awrite(a, type, &v) < 0)
        throw RuntimeFailure("cannot write attribute '" + name + "'");
}
} // namespace

void attr(hid_t obj, const std::string& name, double value) {
    scalar_attr(obj, name, H5T_NATIVE_DOUBLE, value);
}
void attr(hid_t obj, const std::string& name, int64_t value) {
    scalar_attr(obj, name, H5T_NATIVE_INT64, value);
}
void attr(hid_t obj, const std::string& name, const std::string& value) {
    quiet();
    if (H5Aexists(obj, name.c_str()) > 0)
        H5Adelete(obj, name.c_str());
    Handle type(H5Tcopy(H5T_C_S1));
    H5Tset_size(type, value.empty() ? 1 : value.size());
    H5Tset_strpad(type, H5T_STR_NULLTERM);
    Handle space(H5Screate(H5S_SCALAR));
    Handle a(H5Acreate2(obj, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT));
    std::string padded = value.empty() ? std::string(1, '\0') : value;
    if (!a.valid() || H5Awrite(a, type, padded.data()) < 0)
        throw RuntimeFailure("cannot write attribute '" + name + "'");
}

bool has_attr(hid_t obj, const std::string& name) {
    quiet();
    return H5Aexists(obj, name.c_str()) > 0;
}

double read_attr_double(hid_t obj, const std::string& name) {
    quiet();
    if (!has_attr(obj, name))
        throw InputError("HDF5 file '" + file_name(obj) + "' has no attribute '" + name + "'");
    Handle a(H5Aopen(obj, name.c_str(), H5P_DEFAULT));
    double v = 0;
    if (H5Aread(a, H5T_NATIVE_DOUBLE, &v) < 0)
        throw InputError("HDF5 file '" + file_name(obj) + "': unreadable attribute '" + name + "'");
    return v;
}

int64_t read_attr_int(hid_t obj, const std::string& name) {
    quiet();
    if (!has_attr(obj, name))
        throw InputError("HDF5 file '" + file_name(obj) + "' has no attribute '" + name + "'");
    Handle a(H5Aopen(obj, name.c_str(), H5P_DEFAULT));
    int64_t v = 0;
    if (H5Aread(a, H5T_NATIVE_INT64, &v) < 0)
        throw InputError("HDF5 file '" + file_name(obj) + "': unreadable attribute '" + name + "'");
    return v;
}

std::string read_attr_string(hid_t obj, const std::string& name) {
    quiet();
    if (!has_attr(obj, name))
        throw InputError("HDF5 file '" + file_name(obj) + "' has no attribute '" + name + "'");
    Handle a(H5Aopen(obj, name.c_str(), H5P_DEFAULT));
    Handle type(H5Aget_type(a));
    if (H5Tget_class(type) != H5T_STRING)
        throw InputError("HDF5 file '" + file_name(obj) + "': attribute '" + name +
                         "' is not a string");
    if (H5Tis_variable_str(type) > 0)
        throw InputError("attribute '" + name + "' is a variable-length string (unsupported)");
    size_t size = H5Tget_size(type);
    if (size > (1u << 20))
        throw InputError("attribute '" + name + "' is implausibly long");
    std::string buf(size, '\0');
    Handle mem(H5Tcopy(H5T_C_S1));
    H5Tset_size(mem, size);
    if (H5Aread(a, mem, buf.data()) < 0)
        throw InputError("HDF5 file '" + file_name(obj) + "': unreadable attribute '" + name + "'");
    auto nul = buf.find('\0');
    if (nul != std::string::npos)
        buf.resize(nul);
    return buf;
}

} // namespace mush::h5
