#include "message_file.hpp"

#include "common/error.hpp"
#include "common/run_directory.hpp"

#include <fstream>
#include <iterator>
#include <string_view>
#include <vector>

namespace mush::coupler {

void save_message(const std::filesystem::path& dir, const std::string& name,
                  const exchange::Message& m) {
    std::filesystem::create_directories(dir);
    const auto img = m.encode();
    write_file_atomic(dir / name,
                      std::string_view(reinterpret_cast<const char*>(img.data()), img.size()));
}

exchange::Message load_message(const std::filesystem::path& file,
                               const exchange::MessageSpec& spec) {
    std::ifstream in(file, std::ios::binary);
    if (!in)
        throw InputError("cannot read message file '" + file.string() + "'");
    std::vector<char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    try {
        return exchange::Message::decode(spec, reinterpret_cast<const std::byte*>(bytes.data()),
                                         bytes.size());
    } catch (const exchange::SchemaError& e) {
        throw InputError("message file '" + file.string() + "': " + e.what());
    }
}

} // namespace mush::coupler
