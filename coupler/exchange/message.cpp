#include "message.hpp"

#include "common/error.hpp"
#include "common/h5io.hpp"

#include <algorithm>
#include <cstring>
#include <hdf5.h>

namespace mush::exchange {

namespace {
DType dtype_of(const Message::Array& a) {
    if (std::holds_alternative<std::vector<double>>(a))
        return DType::F64;
    if (std::holds_alternative<std::vector<int64_t>>(a))
        return DType::I64;
    return DType::U8;
}

hid_t native(DType t) {
    switch (t) {
    case DType::F64: return H5T_NATIVE_DOUBLE;
    case DType::I64: return H5T_NATIVE_INT64;
    case DType::U8: return H5T_NATIVE_UINT8;
    }
    return H5T_NATIVE_DOUBLE;
}

size_t element_size(DType t) {
    return t == DType::U8 ? 1 : 8;
}

const void* raw(const Message::Array& a) {
    return std::visit([](const auto& v) { return static_cast<const void*>(v.data()); }, a);
}

size_t count(const std::vector<size_t>& shape) {
    size_t n = 1;
    for (auto s : shape)
        n *= s;
    return n;
}

bool is_literal(const std::string& d) {
    return !d.empty() && d[0] >= '0' && d[0] <= '9';
}

// Binds symbolic dimensions across datasets; throws naming the dataset and dimension.
class ShapeBinder {
  public:
    explicit ShapeBinder(const MessageSpec& m) : m_(m) {}
    void bind(const DatasetSpec& d, const std::vector<size_t>& shape) {
        if (shape.size() != d.dims.size())
            throw SchemaError(m_.name + ": dataset '" + d.name + "' has rank " +
                              std::to_string(shape.size()) + ", schema says " +
                              std::to_string(d.dims.size()));
        for (size_t i = 0; i < shape.size(); ++i) {
            const std::string& sym = d.dims[i];
            if (is_literal(sym)) {
                if (shape[i] != std::stoul(sym))
                    throw SchemaError(m_.name + ": dataset '" + d.name + "' dimension " +
                                      std::to_string(i) + " is " + std::to_string(shape[i]) +
                                      ", schema says " + sym);
                continue;
            }
            auto [it, fresh] = bound_.emplace(sym, std::make_pair(shape[i], d.name));
            if (!fresh && it->second.first != shape[i])
                throw SchemaError(m_.name + ": dataset '" + d.name + "' has " + sym + " = " +
                                  std::to_string(shape[i]) + " but '" + it->second.second +
                                  "' has " + std::to_string(it->second.first));
        }
    }

  private:
    const MessageSpec& m_;
    std::map<std::string, std::pair<size_t, std::string>> bound_;
};

struct PropList {
    hid_t id;
    ~PropList() { H5Pclose(id); }
};
} // namespace

void Message::store(const std::string& name, Array a, std::vector<size_t> shape, DType t) {
    const DatasetSpec* d = spec_->find(name);
    if (!d)
        throw SchemaError(spec_->name + ": no dataset '" + name + "' in schema version " +
                          std::to_string(schema_version));
    if (d->dtype != t)
        throw SchemaError(spec_->name + ": dataset '" + name + "' must be " + dtype_name(d->dtype) +
                          ", got " + dtype_name(t));
    if (d->dims.size() != shape.size())
        throw SchemaError(spec_->name + ": dataset '" + name + "' must have rank " +
                          std::to_string(d->dims.size()));
    size_t n = std::visit([](const auto& v) { return v.size(); }, a);
    if (n != count(shape))
        throw SchemaError(spec_->name + ": dataset '" + name + "' holds " + std::to_string(n) +
                          " values, its shape needs " + std::to_string(count(shape)));
    data_[name] = std::move(a);
    shapes_[name] = std::move(shape);
}

void Message::put(const std::string& n, std::vector<double> v, std::vector<size_t> s) {
    store(n, std::move(v), std::move(s), DType::F64);
}
void Message::put(const std::string& n, std::vector<int64_t> v, std::vector<size_t> s) {
    store(n, std::move(v), std::move(s), DType::I64);
}
void Message::put(const std::string& n, std::vector<uint8_t> v, std::vector<size_t> s) {
    store(n, std::move(v), std::move(s), DType::U8);
}

namespace {
template <typename T>
const std::vector<T>& typed(const std::map<std::string, Message::Array>& data,
                            const MessageSpec& spec, const std::string& name) {
    auto it = data.find(name);
    if (it == data.end())
        throw SchemaError(spec.name + ": dataset '" + name + "' is missing");
    if (!std::holds_alternative<std::vector<T>>(it->second))
        throw SchemaError(spec.name + ": dataset '" + name + "' read with the wrong type");
    return std::get<std::vector<T>>(it->second);
}
} // namespace

const std::vector<double>& Message::f64(const std::string& n) const {
    return typed<double>(data_, *spec_, n);
}
const std::vector<int64_t>& Message::i64(const std::string& n) const {
    return typed<int64_t>(data_, *spec_, n);
}
const std::vector<uint8_t>& Message::u8(const std::string& n) const {
    return typed<uint8_t>(data_, *spec_, n);
}
std::vector<double>& Message::f64_mut(const std::string& n) {
    return const_cast<std::vector<double>&>(typed<double>(data_, *spec_, n));
}

std::vector<uint8_t>& Message::u8_mut(const std::string& n) {
    return const_cast<std::vector<uint8_t>&>(typed<uint8_t>(data_, *spec_, n));
}

const std::vector<size_t>& Message::shape(const std::string& name) const {
    auto it = shapes_.find(name);
    if (it == shapes_.end())
        throw SchemaError(spec_->name + ": dataset '" + name + "' is missing");
    return it->second;
}

size_t Message::dim(const std::string& symbol) const {
    for (const auto& d : spec_->datasets)
        for (size_t i = 0; i < d.dims.size(); ++i)
            if (d.dims[i] == symbol && shapes_.count(d.name))
                return shapes_.at(d.name)[i];
    throw SchemaError(spec_->name + ": dimension '" + symbol + "' is not set by any dataset");
}

size_t Message::payload_bytes() const {
    size_t b = 0;
    for (const auto& [name, a] : data_)
        b += count(shapes_.at(name)) * element_size(dtype_of(a));
    return b;
}

void Message::check_complete() const {
    ShapeBinder binder(*spec_);
    for (const auto& d : spec_->datasets) {
        auto it = shapes_.find(d.name);
        if (it == shapes_.end())
            throw SchemaError(spec_->name + ": dataset '" + d.name + "' is missing");
        binder.bind(d, it->second);
    }
}

namespace {
// The HDF5 core driver keeps the file in memory obtained through these callbacks: we hand it the
// destination buffer itself (the shared-memory payload), so the image is built in place and never
// copied. A request beyond the capacity fails, and HDF5 reports a failed write.
struct InPlaceImage {
    std::byte* dest;
    size_t cap;
};
void* image_malloc(size_t size, H5FD_file_image_op_t, void* udata) {
    auto* im = static_cast<InPlaceImage*>(udata);
    return size <= im->cap ? im->dest : nullptr;
}
void* image_memcpy(void* dest, const void* src, size_t size, H5FD_file_image_op_t, void*) {
    if (dest != src)
        std::memmove(dest, src, size);
    return dest;
}
void* image_realloc(void* ptr, size_t size, H5FD_file_image_op_t, void* udata) {
    auto* im = static_cast<InPlaceImage*>(udata);
    if (ptr && ptr != im->dest)
        return nullptr;
    return size <= im->cap ? im->dest : nullptr;
}
herr_t image_free(void*, H5FD_file_image_op_t, void*) {
    return 0;
}
void* udata_copy(void* udata) {
    return udata;
}
herr_t udata_free(void*) {
    return 0;
}
} // namespace

// Where the raw data of each dataset (and of step and time) lies in an image. Regions are sorted
// by offset and do not overlap; `dataset` indexes the spec's datasets, or is kStep / kTime.
struct Message::Layout {
    static constexpr int kStep = -1, kTime = -2;
    struct Region {
        size_t offset, bytes;
        int dataset;
    };
    std::vector<std::byte> image;
    std::vector<Region> regions;
    std::map<std::string, std::vector<size_t>> shapes;
    std::string command;
};

namespace {
// Calls f(offset, bytes) for every span of the image that is not raw data: the metadata.
template <typename F>
void for_each_gap(const Message::Layout& L, F&& f) {
    size_t pos = 0;
    for (const auto& r : L.regions) {
        if (r.offset > pos)
            f(pos, r.offset - pos);
        pos = r.offset + r.bytes;
    }
    if (L.image.size() > pos)
        f(pos, L.image.size() - pos);
}
} // namespace

namespace {
// Completes a layout from the image it describes; leaves it without regions (so that it is
// never used) if they overlap or leave the image.
void keep_layout(const std::shared_ptr<Message::Layout>& L, const std::byte* image, size_t size) {
    std::sort(L->regions.begin(), L->regions.end(),
              [](const auto& a, const auto& b) { return a.offset < b.offset; });
    size_t end = 0;
    for (const auto& r : L->regions) {
        if (r.offset < end || r.offset + r.bytes > size) {
            L->regions.clear();
            L->image.clear();
            return;
        }
        end = r.offset + r.bytes;
    }
    L->image.assign(image, image + size);
}
} // namespace

size_t Message::encode_into(std::byte* dest, size_t cap) const {
    check_complete();
    const Layout* L = layout_.get();
    if (L && L->command == command && L->shapes == shapes_ && L->image.size() <= cap) {
        for_each_gap(
            *L, [&](size_t off, size_t n) { std::memcpy(dest + off, L->image.data() + off, n); });
        for (const auto& r : L->regions) {
            const void* src = r.dataset == Layout::kStep ? static_cast<const void*>(&step)
                              : r.dataset == Layout::kTime
                                  ? static_cast<const void*>(&time_s)
                                  : raw(data_.at(spec_->datasets[size_t(r.dataset)].name));
            std::memcpy(dest + r.offset, src, r.bytes);
        }
        return L->image.size();
    }
    return encode_with_hdf5(dest, cap);
}

size_t Message::encode_with_hdf5(std::byte* dest, size_t cap) const {
    h5::quiet();
    PropList fapl{H5Pcreate(H5P_FILE_ACCESS)};
    size_t estimate = payload_bytes() + 64 * 1024 + 2048 * spec_->datasets.size();
    estimate = (estimate + 4095) / 4096 * 4096;
    if (estimate > cap)
        throw SchemaError(spec_->name + ": message needs about " + std::to_string(estimate) +
                          " bytes, the channel holds " + std::to_string(cap) +
                          " (raise the channel capacity)");
    InPlaceImage im{dest, cap};
    H5FD_file_image_callbacks_t callbacks{
        image_malloc, image_memcpy, image_realloc, image_free, udata_copy, udata_free, &im};
    H5Pset_fapl_core(fapl.id, estimate, 0);
    if (H5Pset_file_image_callbacks(fapl.id, &callbacks) < 0)
        throw SchemaError(spec_->name + ": cannot set HDF5 file image callbacks");
    h5::Handle file(H5Fcreate("mush-exchange-image", H5F_ACC_TRUNC, H5P_DEFAULT, fapl.id));
    if (!file.valid())
        throw SchemaError(spec_->name + ": cannot create in-memory HDF5 image");
    PropList dcpl{H5Pcreate(H5P_DATASET_CREATE)};
    H5Pset_layout(dcpl.id, H5D_CONTIGUOUS);
    H5Pset_alloc_time(dcpl.id, H5D_ALLOC_TIME_EARLY);
    H5Pset_fill_time(dcpl.id, H5D_FILL_TIME_NEVER);
    H5Pset_obj_track_times(dcpl.id, false); // the same message, the same bytes
    struct Placement {
        size_t offset, bytes;
        const void* source;
    };
    std::vector<Placement> placements;
    h5::attr(file, "schema_version", schema_version);
    h5::attr(file, "message", spec_->name);
    h5::attr(file, "command", command);
    auto layout = std::make_shared<Layout>();
    layout->shapes = shapes_;
    layout->command = command;
    // Step and time are one-element datasets so that a rewrite of the same layout can patch them.
    auto scalar = [&](const char* name, hid_t type, const char* unit, const void* value,
                      int region) {
        const hsize_t one = 1;
        h5::Handle space(H5Screate_simple(1, &one, nullptr));
        h5::Handle ds(H5Dcreate2(file, name, type, space, H5P_DEFAULT, dcpl.id, H5P_DEFAULT));
        if (!ds.valid())
            throw SchemaError(spec_->name + ": cannot create dataset '" + name + "'");
        h5::attr(ds, "units", std::string(unit));
        haddr_t offset = H5Dget_offset(ds);
        if (offset == HADDR_UNDEF)
            throw SchemaError(spec_->name + ": dataset '" + name + "' has no storage");
        placements.push_back({static_cast<size_t>(offset), 8, value});
        layout->regions.push_back({static_cast<size_t>(offset), 8, region});
    };
    scalar("step", H5T_NATIVE_INT64, "1", &step, Layout::kStep);
    scalar("time", H5T_NATIVE_DOUBLE, "s", &time_s, Layout::kTime);
    for (size_t di = 0; di < spec_->datasets.size(); ++di) {
        const auto& d = spec_->datasets[di];
        const auto& shape = shapes_.at(d.name);
        auto slash = d.name.rfind('/');
        h5::Handle group;
        hid_t loc = file;
        std::string leaf = d.name;
        if (slash != std::string::npos) {
            group = h5::open_or_create_group(file, d.name.substr(0, slash));
            loc = group;
            leaf = d.name.substr(slash + 1);
        }
        std::vector<hsize_t> dims(shape.begin(), shape.end());
        h5::Handle space(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr));
        // Contiguous storage allocated at creation, never filled: the raw bytes are copied in
        // place below, once the file layout is final.
        h5::Handle ds(H5Dcreate2(loc, leaf.c_str(), native(d.dtype), space, H5P_DEFAULT, dcpl.id,
                                 H5P_DEFAULT));
        if (!ds.valid())
            throw SchemaError(spec_->name + ": cannot create dataset '" + d.name + "'");
        h5::attr(ds, "units", d.unit);
        size_t nbytes = count(shape) * element_size(d.dtype);
        haddr_t offset = nbytes > 0 ? H5Dget_offset(ds) : 0;
        if (nbytes > 0 && offset == HADDR_UNDEF)
            throw SchemaError(spec_->name + ": dataset '" + d.name + "' has no storage");
        placements.push_back({static_cast<size_t>(offset), nbytes, raw(data_.at(d.name))});
        if (nbytes > 0)
            layout->regions.push_back({static_cast<size_t>(offset), nbytes, int(di)});
    }
    // The flush writes all metadata and grows the in-memory file to its end (zero-filled); only
    // then do the raw bytes go in, each dataset with one memcpy.
    if (H5Fflush(file, H5F_SCOPE_GLOBAL) < 0)
        throw SchemaError(spec_->name + ": encoded message does not fit in " + std::to_string(cap) +
                          " bytes (raise the channel capacity)");
    ssize_t size = H5Fget_file_image(file, nullptr, 0);
    if (size <= 0)
        throw SchemaError(spec_->name + ": cannot take the HDF5 file image");
    for (const auto& p : placements) {
        if (p.offset + p.bytes > static_cast<size_t>(size))
            throw SchemaError(spec_->name + ": dataset storage lies outside the image");
        std::memcpy(dest + p.offset, p.source, p.bytes);
    }
    // Closing finalises the superblock in place (it clears the open-for-write flag).
    file.reset();
    keep_layout(layout, dest, static_cast<size_t>(size));
    layout_ = layout;
    return static_cast<size_t>(size);
}

std::vector<std::byte> Message::encode() const {
    size_t cap = payload_bytes() + 256 * 1024 + 4096 * spec_->datasets.size();
    std::vector<std::byte> buf(cap);
    buf.resize(encode_into(buf.data(), buf.size()));
    return buf;
}

Message Message::decode(const MessageSpec& spec, const std::byte* image, size_t size) {
    Message m(spec);
    decode_into(image, size, m);
    return m;
}

void Message::decode_into(const std::byte* image, size_t size, Message& m) {
    const Layout* L = m.layout_.get();
    bool same = L && !L->regions.empty() && L->image.size() == size;
    if (same)
        for_each_gap(*L, [&](size_t off, size_t n) {
            same = same && std::memcmp(image + off, L->image.data() + off, n) == 0;
        });
    if (!same) {
        decode_with_hdf5(image, size, m);
        return;
    }
    // Byte for byte the metadata of an image already validated: only the raw data differ.
    for (const auto& r : L->regions) {
        if (r.dataset == Layout::kStep) {
            std::memcpy(&m.step, image + r.offset, 8);
            continue;
        }
        if (r.dataset == Layout::kTime) {
            std::memcpy(&m.time_s, image + r.offset, 8);
            continue;
        }
        const auto& name = m.spec().datasets[size_t(r.dataset)].name;
        void* dst = std::visit(
            [&](auto& vec) {
                vec.resize(r.bytes / sizeof(vec[0]));
                return static_cast<void*>(vec.data());
            },
            m.data_.at(name));
        std::memcpy(dst, image + r.offset, r.bytes);
    }
    m.command = L->command;
    m.shapes_ = L->shapes;
}

void Message::decode_with_hdf5(const std::byte* image, size_t size, Message& m) {
    const MessageSpec& spec = m.spec();
    h5::quiet();
    m.layout_.reset();
    if (size < 8 || std::memcmp(image, "\x89HDF\r\n\x1a\n", 8) != 0)
        throw SchemaError(spec.name + ": payload is not an HDF5 file image");
    // Read in place: the core driver is handed the image itself through the same callbacks as
    // encode_into (H5LTopen_file_image would do as much, but leaks its callback data on every
    // open in HDF5 1.10: 72 bytes per message, a slow leak over a long run).
    InPlaceImage im{const_cast<std::byte*>(image), size};
    PropList fapl{H5Pcreate(H5P_FILE_ACCESS)};
    H5FD_file_image_callbacks_t callbacks{
        image_malloc, image_memcpy, image_realloc, image_free, udata_copy, udata_free, &im};
    H5Pset_fapl_core(fapl.id, 64 * 1024, 0);
    if (H5Pset_file_image_callbacks(fapl.id, &callbacks) < 0 ||
        H5Pset_file_image(fapl.id, im.dest, size) < 0)
        throw SchemaError(spec.name + ": cannot hand the image to HDF5");
    hid_t fid = H5Fopen("mush-exchange-image", H5F_ACC_RDONLY, fapl.id);
    if (fid < 0)
        throw SchemaError(spec.name + ": payload is a damaged HDF5 image");
    h5::Handle file(fid);
    try {
        int64_t version = h5::read_attr_int(file, "schema_version");
        if (version != schema_version)
            throw SchemaError(spec.name + ": schema version " + std::to_string(version) +
                              ", this build speaks version " + std::to_string(schema_version));
        std::string name = h5::read_attr_string(file, "message");
        if (name != spec.name)
            throw SchemaError("expected message '" + spec.name + "', got '" + name + "'");
        m.command = h5::has_attr(file, "command") ? h5::read_attr_string(file, "command")
                                                  : std::string("advance");
    } catch (const InputError& e) {
        throw SchemaError(spec.name + ": " + e.what());
    }
    auto layout = std::make_shared<Layout>();
    bool layout_ok = true; // every dataset contiguous, native and inside the image
    auto scalar = [&](const char* name, DType t, const char* unit, void* value, int region) {
        if (!h5::exists(file, name))
            throw SchemaError(spec.name + ": dataset '" + std::string(name) + "' is missing");
        h5::Handle ds(H5Dopen2(file, name, H5P_DEFAULT));
        h5::Handle type(H5Dget_type(ds));
        h5::Handle space(H5Dget_space(ds));
        if (!ds.valid() || H5Tget_class(type) != (t == DType::F64 ? H5T_FLOAT : H5T_INTEGER) ||
            H5Tget_size(type) != 8 || H5Sget_simple_extent_npoints(space) != 1)
            throw SchemaError(spec.name + ": dataset '" + std::string(name) + "' is not one " +
                              dtype_name(t));
        std::string units;
        try {
            units = h5::read_attr_string(ds, "units");
        } catch (const InputError&) {
        }
        if (units != unit)
            throw SchemaError(spec.name + ": dataset '" + std::string(name) + "' is in '" + units +
                              "', schema says '" + unit + "'");
        if (H5Dread(ds, native(t), H5S_ALL, H5S_ALL, H5P_DEFAULT, value) < 0)
            throw SchemaError(spec.name + ": dataset '" + std::string(name) + "' cannot be read");
        haddr_t offset = H5Dget_offset(ds);
        if (offset == HADDR_UNDEF || H5Tequal(type, native(t)) <= 0)
            layout_ok = false;
        else
            layout->regions.push_back({static_cast<size_t>(offset), 8, region});
    };
    scalar("step", DType::I64, "1", &m.step, Layout::kStep);
    scalar("time", DType::F64, "s", &m.time_s, Layout::kTime);
    ShapeBinder binder(spec);
    for (size_t di = 0; di < spec.datasets.size(); ++di) {
        const auto& d = spec.datasets[di];
        if (!h5::exists(file, d.name))
            throw SchemaError(spec.name + ": dataset '" + d.name + "' is missing");
        h5::Handle ds(H5Dopen2(file, d.name.c_str(), H5P_DEFAULT));
        if (!ds.valid())
            throw SchemaError(spec.name + ": dataset '" + d.name + "' cannot be opened");
        h5::Handle type(H5Dget_type(ds));
        H5T_class_t cls = H5Tget_class(type);
        bool ok = (d.dtype == DType::F64 && cls == H5T_FLOAT && H5Tget_size(type) == 8) ||
                  (d.dtype != DType::F64 && cls == H5T_INTEGER &&
                   H5Tget_size(type) == element_size(d.dtype));
        if (!ok)
            throw SchemaError(spec.name + ": dataset '" + d.name + "' is not " +
                              dtype_name(d.dtype));
        h5::Handle space(H5Dget_space(ds));
        int rank = H5Sget_simple_extent_ndims(space);
        if (rank < 0 || rank > 8)
            throw SchemaError(spec.name + ": dataset '" + d.name + "' has an unreadable shape");
        std::vector<hsize_t> dims(static_cast<size_t>(rank));
        H5Sget_simple_extent_dims(space, dims.data(), nullptr);
        std::vector<size_t> shape(dims.begin(), dims.end());
        binder.bind(d, shape);
        size_t n = count(shape);
        if (n * element_size(d.dtype) > size)
            throw SchemaError(spec.name + ": dataset '" + d.name +
                              "' claims more data than the image holds");
        std::string units;
        try {
            units = h5::read_attr_string(ds, "units");
        } catch (const InputError&) {
            throw SchemaError(spec.name + ": dataset '" + d.name + "' has no units attribute");
        }
        if (units != d.unit)
            throw SchemaError(spec.name + ": dataset '" + d.name + "' is in '" + units +
                              "', schema says '" + d.unit + "'");
        // Reuse the storage the message already has: no fresh pages to fault in per step.
        auto it = m.data_.find(d.name);
        bool reuse = it != m.data_.end();
        switch (d.dtype) {
        case DType::F64:
            if (!reuse || !std::holds_alternative<std::vector<double>>(it->second))
                it = m.data_.insert_or_assign(d.name, std::vector<double>()).first;
            break;
        case DType::I64:
            if (!reuse || !std::holds_alternative<std::vector<int64_t>>(it->second))
                it = m.data_.insert_or_assign(d.name, std::vector<int64_t>()).first;
            break;
        case DType::U8:
            if (!reuse || !std::holds_alternative<std::vector<uint8_t>>(it->second))
                it = m.data_.insert_or_assign(d.name, std::vector<uint8_t>()).first;
            break;
        }
        void* dst = std::visit(
            [&](auto& vec) {
                vec.resize(n);
                return static_cast<void*>(vec.data());
            },
            it->second);
        // Contiguous native-order data is copied straight out of the image; anything else
        // (chunked, compressed, foreign byte order: another writer's choice) goes through HDF5.
        haddr_t offset = n > 0 ? H5Dget_offset(ds) : HADDR_UNDEF;
        size_t nbytes = n * element_size(d.dtype);
        if (offset != HADDR_UNDEF && H5Tequal(type, native(d.dtype)) > 0 &&
            offset + nbytes <= size) {
            std::memcpy(dst, image + offset, nbytes);
            if (nbytes > 0)
                layout->regions.push_back({static_cast<size_t>(offset), nbytes, int(di)});
        } else {
            if (n > 0 && H5Dread(ds, native(d.dtype), H5S_ALL, H5S_ALL, H5P_DEFAULT, dst) < 0)
                throw SchemaError(spec.name + ": dataset '" + d.name + "' cannot be read");
            layout_ok = layout_ok && n == 0;
        }
        m.shapes_[d.name] = shape;
    }
    if (layout_ok) {
        layout->shapes = m.shapes_;
        layout->command = m.command;
        keep_layout(layout, image, size);
        m.layout_ = layout;
    }
}

bool Message::operator==(const Message& o) const {
    return spec_ == o.spec_ && step == o.step && time_s == o.time_s && command == o.command &&
           data_ == o.data_ && shapes_ == o.shapes_;
}

} // namespace mush::exchange
