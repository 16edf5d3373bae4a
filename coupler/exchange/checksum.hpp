#pragma once
// A fast 64-bit checksum of the payload (four independent multiply-rotate lanes over 8-byte
// words, so it runs near memory speed). It detects corruption, not tampering.
#include <cstddef>
#include <cstdint>

namespace mush::exchange {

uint64_t checksum64(const void* data, size_t size);

} // namespace mush::exchange
