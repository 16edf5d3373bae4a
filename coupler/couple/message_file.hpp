#pragma once
// One exchange message as an .h5 file: its HDF5 image, as it travelled. Records (--record),
// dumps (--dump-exchange), replays and the parallel scheme's pending forces use it.
#include "exchange/message.hpp"

#include <filesystem>
#include <string>

namespace mush::coupler {

// Writes `m` to dir/name (atomically: a temporary name, then a rename); creates `dir`.
void save_message(const std::filesystem::path& dir, const std::string& name,
                  const exchange::Message& m);

// Reads and validates a message of `spec`; InputError names the file and what is wrong.
exchange::Message load_message(const std::filesystem::path& file,
                               const exchange::MessageSpec& spec);

} // namespace mush::coupler
