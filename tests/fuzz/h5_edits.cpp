#include "h5_edits.hpp"

#include "common/h5io.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <hdf5.h>
#include <limits>
#include <unistd.h>

namespace mush::fuzz {

namespace {

// Reads the fuzz bytes front to back; zeros once they run out.
class Bytes {
  public:
    Bytes(const uint8_t* p, size_t n) : p_(p), n_(n) {}
    bool empty() const { return n_ == 0; }
    uint8_t u8() {
        if (n_ == 0)
            return 0;
        --n_;
        return *p_++;
    }
    uint64_t u64() {
        uint64_t v = 0;
        for (int i = 0; i < 8; ++i)
            v = (v << 8) | u8();
        return v;
    }
    // The values that break readers most often, or any bit pattern.
    double f64() {
        static const double special[] = {0.0,
                                         -0.0,
                                         1.0,
                                         -1.0,
                                         std::numeric_limits<double>::quiet_NaN(),
                                         std::numeric_limits<double>::infinity(),
                                         -std::numeric_limits<double>::infinity(),
                                         1e300,
                                         -1e300,
                                         1e-300,
                                         std::numeric_limits<double>::max(),
                                         0.5,
                                         2.0,
                                         -1e-4,
                                         1e-4};
        const uint8_t k = u8();
        if (k < 2 * std::size(special))
            return special[k % std::size(special)];
        const uint64_t bits = u64();
        double v;
        std::memcpy(&v, &bits, sizeof v);
        return v;
    }
    int64_t i64() {
        static const int64_t special[] = {0,
                                          -1,
                                          1,
                                          2,
                                          std::numeric_limits<int64_t>::max(),
                                          std::numeric_limits<int64_t>::min(),
                                          int64_t{1} << 31,
                                          (int64_t{1} << 31) - 1,
                                          int64_t{1} << 32,
                                          -(int64_t{1} << 31),
                                          255,
                                          256,
                                          1000000};
        const uint8_t k = u8();
        if (k < 2 * std::size(special))
            return special[k % std::size(special)];
        return static_cast<int64_t>(u64());
    }
    std::string text() {
        std::string s;
        const uint8_t len = u8() % 12;
        for (uint8_t i = 0; i < len; ++i)
            s += static_cast<char>(u8());
        return s;
    }

  private:
    const uint8_t* p_;
    size_t n_;
};

struct Entry {
    std::string object; // path of a dataset, group or the root "/"
    std::string attr;   // empty: the dataset itself
};

herr_t collect_attr(hid_t, const char* name, const H5A_info_t*, void* op) {
    auto* out = static_cast<std::pair<std::string, std::vector<Entry>*>*>(op);
    out->second->push_back({out->first, name});
    return 0;
}

herr_t collect(hid_t root, const char* name, const H5O_info_t* info, void* op) {
    auto* out = static_cast<std::vector<Entry>*>(op);
    const std::string path = std::string(name) == "." ? "/" : std::string(name);
    if (info->type == H5O_TYPE_DATASET)
        out->push_back({path, ""});
    h5::Handle obj(H5Oopen(root, path.c_str(), H5P_DEFAULT));
    std::pair<std::string, std::vector<Entry>*> ctx{path, out};
    hsize_t idx = 0;
    H5Aiterate2(obj, H5_INDEX_NAME, H5_ITER_INC, &idx, collect_attr, &ctx);
    return 0;
}

std::vector<hsize_t> dims_of(hid_t ds) {
    h5::Handle space(H5Dget_space(ds));
    const int rank = H5Sget_simple_extent_ndims(space);
    std::vector<hsize_t> d(rank > 0 ? static_cast<size_t>(rank) : 0);
    if (rank > 0)
        H5Sget_simple_extent_dims(space, d.data(), nullptr);
    return d;
}

// Recreates dataset `path` with the given type and shape, filled from `values` (cycled).
void recreate(hid_t f, const std::string& path, hid_t type, const std::vector<hsize_t>& dims,
              const std::vector<double>& values, bool chunked_empty, const std::string& units) {
    H5Ldelete(f, path.c_str(), H5P_DEFAULT);
    h5::Handle space(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr));
    h5::Handle dcpl(H5Pcreate(H5P_DATASET_CREATE));
    if (chunked_empty) {
        std::vector<hsize_t> chunk(dims.size(), 1);
        for (size_t i = 0; i < dims.size(); ++i)
            chunk[i] = std::max<hsize_t>(1, std::min<hsize_t>(dims[i], 64));
        H5Pset_chunk(dcpl, static_cast<int>(dims.size()), chunk.data());
    }
    h5::Handle lcpl(H5Pcreate(H5P_LINK_CREATE));
    H5Pset_create_intermediate_group(lcpl, 1);
    h5::Handle ds(H5Dcreate2(f, path.c_str(), type, space, lcpl, dcpl, H5P_DEFAULT));
    if (!ds.valid())
        return;
    h5::attr(ds, "units", units);
    if (chunked_empty)
        return; // declares the elements, stores none
    hsize_t n = 1;
    for (auto d : dims)
        n *= d;
    if (n == 0)
        return;
    std::vector<double> v(n, 0.0);
    for (hsize_t i = 0; i < n && !values.empty(); ++i)
        v[i] = values[i % values.size()];
    H5Dwrite(ds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
}

std::string units_of(hid_t ds) {
    try {
        return h5::has_attr(ds, "units") ? h5::read_attr_string(ds, "units") : std::string();
    } catch (const std::exception&) {
        return "";
    }
}

void edit_dataset(hid_t f, const std::string& path, Bytes& in) {
    std::vector<hsize_t> dims;
    std::vector<double> values;
    h5::Handle type;
    std::string units;
    bool is_float = false;
    {
        h5::Handle ds(H5Dopen2(f, path.c_str(), H5P_DEFAULT));
        if (!ds.valid())
            return;
        dims = dims_of(ds);
        type = h5::Handle(H5Dget_type(ds));
        is_float = H5Tget_class(type) == H5T_FLOAT;
        units = units_of(ds);
        hsize_t n = 1;
        for (auto d : dims)
            n *= d;
        if (n > (1u << 20))
            return;
        values.resize(n);
        if (n > 0 &&
            H5Dread(ds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()) < 0)
            return;
    }
    auto value = [&] { return is_float ? in.f64() : static_cast<double>(in.i64()); };
    switch (in.u8() % 8) {
    case 0: // one element
    case 1:
        if (!values.empty())
            values[in.u64() % values.size()] = value();
        recreate(f, path, type, dims, values, false, units);
        break;
    case 2: // every element
        std::fill(values.begin(), values.end(), value());
        recreate(f, path, type, dims, values, false, units);
        break;
    case 3: { // another shape: one dimension changed, or another rank
        std::vector<hsize_t> d = dims;
        const uint8_t how = in.u8();
        if (how % 3 == 0 || d.empty()) {
            d.assign(1 + in.u8() % 3, 0);
            for (auto& x : d)
                x = in.u8() % 9;
        } else {
            const size_t k = in.u8() % d.size();
            d[k] = how % 3 == 1 ? d[k] + 1 : (d[k] > 0 ? d[k] - 1 : 0);
        }
        recreate(f, path, type, d, values, false, units);
        break;
    }
    case 4: { // the other type class, or a narrower one
        static const hid_t* types[] = {&H5T_NATIVE_DOUBLE_g, &H5T_NATIVE_FLOAT_g,
                                       &H5T_NATIVE_LLONG_g,  &H5T_NATIVE_INT_g,
                                       &H5T_NATIVE_UCHAR_g,  &H5T_NATIVE_SHORT_g};
        H5open();
        recreate(f, path, *types[in.u8() % std::size(types)], dims, values, false, units);
        break;
    }
    case 5: // gone
        H5Ldelete(f, path.c_str(), H5P_DEFAULT);
        break;
    case 6: { // declared far larger than stored
        std::vector<hsize_t> d = dims.empty() ? std::vector<hsize_t>{1} : dims;
        d[0] = hsize_t(1) << (20 + in.u8() % 20);
        recreate(f, path, type, d, {}, true, units);
        break;
    }
    case 7: // other units
        recreate(f, path, type, dims, values, false, in.text());
        break;
    }
}

void edit_attribute(hid_t f, const Entry& e, Bytes& in) {
    h5::Handle obj(H5Oopen(f, e.object.c_str(), H5P_DEFAULT));
    if (!obj.valid())
        return;
    const uint8_t op = in.u8() % 5;
    bool is_string = false, is_float = false;
    {
        h5::Handle a(H5Aopen(obj, e.attr.c_str(), H5P_DEFAULT));
        if (!a.valid())
            return;
        h5::Handle t(H5Aget_type(a));
        is_string = H5Tget_class(t) == H5T_STRING;
        is_float = H5Tget_class(t) == H5T_FLOAT;
    }
    H5Adelete(obj, e.attr.c_str());
    switch (op) {
    case 0: // a new value of the same kind
    case 1:
        if (is_string)
            h5::attr(obj, e.attr, in.text());
        else if (is_float)
            h5::attr(obj, e.attr, in.f64());
        else
            h5::attr(obj, e.attr, in.i64());
        break;
    case 2: // another kind
        if (is_float)
            h5::attr(obj, e.attr, in.i64());
        else
            h5::attr(obj, e.attr, in.f64());
        break;
    case 3: // a string
        h5::attr(obj, e.attr, in.text());
        break;
    case 4: // gone
        break;
    }
}

void apply(hid_t f, Bytes& in) {
    for (int k = 0; k < 6 && !in.empty(); ++k) {
        std::vector<Entry> entries;
        H5Ovisit(f, H5_INDEX_NAME, H5_ITER_INC, collect, &entries);
        if (entries.empty())
            return;
        const uint16_t hi = in.u8(), lo = in.u8();
        const Entry e = entries[((hi << 8) | lo) % entries.size()];
        if (e.attr.empty())
            edit_dataset(f, e.object, in);
        else
            edit_attribute(f, e, in);
    }
}

} // namespace

bool edited_copy(const std::string& base, const std::string& out, const uint8_t* data,
                 size_t size) {
    h5::quiet();
    std::error_code ec;
    std::filesystem::copy_file(base, out, std::filesystem::copy_options::overwrite_existing, ec);
    if (ec)
        return false;
    hid_t f = H5Fopen(out.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    if (f < 0)
        return false;
    Bytes in(data, size);
    apply(f, in);
    return H5Fclose(f) >= 0;
}

bool edited_image(const std::vector<std::byte>& base, const uint8_t* data, size_t size,
                  std::vector<std::byte>& out) {
    const std::string a = "/dev/shm/mush-fuzz-image-" + std::to_string(::getpid()) + ".h5";
    const std::string b = a + ".edited.h5";
    {
        std::ofstream o(a, std::ios::binary);
        o.write(reinterpret_cast<const char*>(base.data()),
                static_cast<std::streamsize>(base.size()));
    }
    const bool ok = edited_copy(a, b, data, size);
    if (ok) {
        std::ifstream i(b, std::ios::binary);
        std::string s((std::istreambuf_iterator<char>(i)), std::istreambuf_iterator<char>());
        out.resize(s.size());
        std::memcpy(out.data(), s.data(), s.size());
    }
    ::unlink(a.c_str());
    ::unlink(b.c_str());
    return ok;
}

} // namespace mush::fuzz
