#pragma once
// Structure-aware fuzzing of mush's HDF5 readers. The fuzz input is not an HDF5 file but a list
// of edits applied through the HDF5 API to a good file that mush wrote (a snapshot, a
// checkpoint, an exchange image): values set to NaN, infinities, negatives, huge or off-by-one
// integers; datasets reshaped, retyped, declared far larger than stored or deleted; attributes
// set, retyped or deleted; units changed. The edited file is well-formed HDF5, so what is fuzzed
// is mush's own reading and validation, not libhdf5's parser of damaged metadata (raw-byte
// fuzzing reaches bugs inside libhdf5 1.10 within seconds: docs/reliability.md).
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace mush::fuzz {

// Copies the HDF5 file `base` to `out` and applies the edits the fuzz bytes describe. Returns
// false if the file could not be built (then the input is of no interest).
bool edited_copy(const std::string& base, const std::string& out, const uint8_t* data, size_t size);

// The same, from and to bytes (for exchange images, which are HDF5 files in memory).
bool edited_image(const std::vector<std::byte>& base, const uint8_t* data, size_t size,
                  std::vector<std::byte>& out);

} // namespace mush::fuzz
