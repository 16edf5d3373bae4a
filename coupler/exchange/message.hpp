#pragma once
// A message: the datasets of one MessageSpec plus its step and time, held in memory as typed
// arrays. encode() turns it into a complete HDF5 file image (core driver, no backing store);
// decode() validates an image against the spec (version, presence, dtype, shape, units) and reads
// it back, naming exactly what is wrong when it refuses.
#include "schema.hpp"

#include <cstddef>
#include <cstdint>
#include <map>
#include <memory>
#include <span>
#include <stdexcept>
#include <string>
#include <variant>
#include <vector>

namespace mush::exchange {

struct SchemaError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

class Message {
  public:
    using Array = std::variant<std::vector<double>, std::vector<int64_t>, std::vector<uint8_t>>;

    explicit Message(const MessageSpec& spec) : spec_(&spec) {}
    const MessageSpec& spec() const { return *spec_; }

    int64_t step = 0;
    double time_s = 0.0;
    // What the receiver is asked to do with it: "advance" (the default), "checkpoint" (write a
    // checkpoint for this step, then advance) or "stop" (finish cleanly and exit 0).
    std::string command = "advance";

    // Stores a dataset; its type must be the spec's and `shape` its rank.
    void put(const std::string& name, std::vector<double> data, std::vector<size_t> shape);
    void put(const std::string& name, std::vector<int64_t> data, std::vector<size_t> shape);
    void put(const std::string& name, std::vector<uint8_t> data, std::vector<size_t> shape);

    const std::vector<double>& f64(const std::string& name) const;
    const std::vector<int64_t>& i64(const std::string& name) const;
    const std::vector<uint8_t>& u8(const std::string& name) const;
    std::vector<double>& f64_mut(const std::string& name);
    std::vector<uint8_t>& u8_mut(const std::string& name);
    const std::vector<size_t>& shape(const std::string& name) const;
    bool has(const std::string& name) const { return data_.count(name) != 0; }
    // Value of a symbolic dimension ("n_bodies"), from the datasets stored.
    size_t dim(const std::string& symbol) const;
    size_t payload_bytes() const;

    // Checks every dataset of the spec is present with a consistent shape. Throws SchemaError.
    void check_complete() const;

    // The HDF5 file image of this message.
    std::vector<std::byte> encode() const;
    // Writes the image into `dest` (capacity `cap`); returns its size. Throws SchemaError if it
    // does not fit. Lets a channel encode straight into shared memory.
    size_t encode_into(std::byte* dest, size_t cap) const;
    // Reads an image (which must outlive the call only). Throws SchemaError naming the problem.
    static Message decode(const MessageSpec& spec, const std::byte* image, size_t size);
    // Same, into an existing message of the same spec, reusing its storage.
    static void decode_into(const std::byte* image, size_t size, Message& out);

    bool operator==(const Message& o) const;

    // The image layout this message last went through: the image bytes and where each
    // dataset's raw data lies in them. A message encoded again with the same shapes and command
    // is written by copying the layout's metadata and its own data (no HDF5 calls); an image
    // whose metadata bytes equal the layout's is read the same way. Any other image goes
    // through HDF5 and its full validation, and becomes the new layout.
    struct Layout;

  private:
    void store(const std::string& name, Array a, std::vector<size_t> shape, DType t);
    size_t encode_with_hdf5(std::byte* dest, size_t cap) const;
    static void decode_with_hdf5(const std::byte* image, size_t size, Message& out);
    const MessageSpec* spec_;
    std::map<std::string, Array> data_;
    std::map<std::string, std::vector<size_t>> shapes_;
    // Shared between copies of a message (it depends on the spec, shapes and command only, and
    // is replaced, never changed, when they change).
    mutable std::shared_ptr<const Layout> layout_;
};

} // namespace mush::exchange
