#pragma once
// Small RAII layer over the HDF5 C API: files, groups, datasets that always carry a `units`
// attribute, and reads that check shape and type and name what is wrong. No HDF5 error stack is
// printed; failures become exceptions that name the file and the dataset.
#include <cstdint>
#include <filesystem>
#include <hdf5.h>
#include <string>
#include <vector>

namespace mush::h5 {

// Owns one HDF5 identifier and closes it with the right H5*close.
class Handle {
  public:
    Handle() = default;
    explicit Handle(hid_t id) : id_(id) {}
    ~Handle() { reset(); }
    Handle(Handle&& o) noexcept : id_(o.id_) { o.id_ = H5I_INVALID_HID; }
    Handle& operator=(Handle&& o) noexcept {
        if (this != &o) {
            reset();
            id_ = o.id_;
            o.id_ = H5I_INVALID_HID;
        }
        return *this;
    }
    Handle(const Handle&) = delete;
    Handle& operator=(const Handle&) = delete;
    hid_t id() const { return id_; }
    operator hid_t() const { return id_; }
    bool valid() const { return id_ >= 0; }
    void reset();
    hid_t release() { // gives up ownership without closing
        const hid_t id = id_;
        id_ = H5I_INVALID_HID;
        return id;
    }

  private:
    hid_t id_ = H5I_INVALID_HID;
};

// Silences HDF5's own error printing (once per process). Called by everything below.
void quiet();

Handle create_file(const std::filesystem::path& path); // truncates
// Closes a file being written and checks that it reached the disk: HDF5 writes most metadata
// only when the file is closed, so a full disk often shows here and nowhere before. Throws
// RuntimeFailure "cannot write '<final_path>': <system error>". Call it before
// AtomicFile::commit(); a Handle that is just destroyed closes without checking.
void close_written(Handle& file, const std::filesystem::path& final_path);
Handle open_file(const std::filesystem::path& path); // read-only; InputError if unreadable
Handle open_or_create_group(hid_t loc, const std::string& path);
Handle open_group(hid_t loc, const std::string& path); // InputError if missing
bool exists(hid_t loc, const std::string& path);
std::string file_name(hid_t loc);

template <typename T>
struct Type;
template <>
struct Type<double> {
    static hid_t native() { return H5T_NATIVE_DOUBLE; }
    static constexpr const char* name = "float64";
};
template <>
struct Type<float> {
    static hid_t native() { return H5T_NATIVE_FLOAT; }
    static constexpr const char* name = "float32";
};
template <>
struct Type<int64_t> {
    static hid_t native() { return H5T_NATIVE_INT64; }
    static constexpr const char* name = "int64";
};
template <>
struct Type<int32_t> {
    static hid_t native() { return H5T_NATIVE_INT32; }
    static constexpr const char* name = "int32";
};
template <>
struct Type<uint8_t> {
    static hid_t native() { return H5T_NATIVE_UINT8; }
    static constexpr const char* name = "uint8";
};
template <>
struct Type<uint16_t> {
    static hid_t native() { return H5T_NATIVE_UINT16; }
    static constexpr const char* name = "uint16";
};

// Writes a dataset of the given shape (row-major) with a `units` attribute (SI, "1" if none).
template <typename T>
void write(hid_t loc, const std::string& name, const T* data, const std::vector<hsize_t>& shape,
           const std::string& units);
template <typename T>
void write(hid_t loc, const std::string& name, const std::vector<T>& data,
           const std::vector<hsize_t>& shape, const std::string& units) {
    write(loc, name, data.data(), shape, units);
}

// Reads a dataset; checks that its rank matches `expected_rank` (if >= 0). Shape goes to `shape`.
template <typename T>
std::vector<T> read(hid_t loc, const std::string& name, std::vector<hsize_t>* shape = nullptr,
                    int expected_rank = -1);

void attr(hid_t obj, const std::string& name, double value);
void attr(hid_t obj, const std::string& name, int64_t value);
void attr(hid_t obj, const std::string& name, const std::string& value);
double read_attr_double(hid_t obj, const std::string& name);
int64_t read_attr_int(hid_t obj, const std::string& name);
std::string read_attr_string(hid_t obj, const std::string& name);
bool has_attr(hid_t obj, const std::string& name);

} // namespace mush::h5
