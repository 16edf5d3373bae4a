#include "checksum.hpp"

#include <array>
#include <cstring>

#if defined(__SSE4_2__)
#include <nmmintrin.h>
#elif defined(__ARM_FEATURE_CRC32)
#include <arm_acle.h>
#endif

namespace mush::exchange {

namespace {
constexpr uint32_t kPolynomial = 0x82F63B78u; // Castagnoli, reflected

constexpr std::array<uint32_t, 256> make_table() {
    std::array<uint32_t, 256> t{};
    for (uint32_t b = 0; b < 256; ++b) {
        uint32_t c = b;
        for (int k = 0; k < 8; ++k)
            c = (c & 1) ? (c >> 1) ^ kPolynomial : c >> 1;
        t[b] = c;
    }
    return t;
}
constexpr std::array<uint32_t, 256> kTable = make_table();

inline uint64_t load(const unsigned char* p) {
    uint64_t v;
    std::memcpy(&v, p, 8); // the words are little-endian on every platform mush builds for
    return v;
}

struct Portable {
    static uint32_t byte(uint32_t crc, unsigned char b) {
        return kTable[(crc ^ b) & 0xFFu] ^ (crc >> 8);
    }
    static uint32_t word(uint32_t crc, uint64_t w) { // its bytes, lowest first, as crc32 takes them
        for (int k = 0; k < 8; ++k)
            crc = byte(crc, static_cast<unsigned char>(w >> (8 * k)));
        return crc;
    }
};

struct Native {
#if defined(__SSE4_2__)
    static uint32_t word(uint32_t crc, uint64_t w) {
        return static_cast<uint32_t>(_mm_crc32_u64(crc, w));
    }
    static uint32_t byte(uint32_t crc, unsigned char b) {
        return _mm_crc32_u8(crc, b);
    }
#elif defined(__ARM_FEATURE_CRC32)
    static uint32_t word(uint32_t crc, uint64_t w) {
        return __crc32cd(crc, w);
    }
    static uint32_t byte(uint32_t crc, unsigned char b) {
        return __crc32cb(crc, b);
    }
#else
    static uint32_t word(uint32_t crc, uint64_t w) {
        return Portable::word(crc, w);
    }
    static uint32_t byte(uint32_t crc, unsigned char b) {
        return Portable::byte(crc, b);
    }
#endif
};

inline uint64_t mix(uint64_t h) {
    h ^= h >> 33;
    h *= 0xC2B2AE3D27D4EB4FULL;
    h ^= h >> 29;
    h *= 0x165667B19E3779F9ULL;
    h ^= h >> 32;
    return h;
}

// Words 3j, 3j + 1, 3j + 2 go to streams a, b, c (each its own start value, so streams that
// trade places do not cancel); what is left after the last whole triple goes to a, word by word
// and then byte by byte.
template <class Crc>
uint64_t checksum(const void* data, size_t size) {
    const auto* p = static_cast<const unsigned char*>(data);
    uint32_t a = 0xFFFFFFFFu, b = 0x9E3779B9u, c = 0x7F4A7C15u;
    size_t i = 0;
    for (; i + 24 <= size; i += 24) {
        a = Crc::word(a, load(p + i));
        b = Crc::word(b, load(p + i + 8));
        c = Crc::word(c, load(p + i + 16));
    }
    for (; i + 8 <= size; i += 8)
        a = Crc::word(a, load(p + i));
    for (; i < size; ++i)
        a = Crc::byte(a, p[i]);
    const uint64_t ab = (static_cast<uint64_t>(~a) << 32) | static_cast<uint64_t>(~b);
    return mix(ab ^ mix(static_cast<uint64_t>(~c) ^ (static_cast<uint64_t>(size) << 32) ^
                        static_cast<uint64_t>(size >> 32)));
}
} // namespace

uint32_t crc32c_update_portable(uint32_t crc, const void* data, size_t size) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (size_t i = 0; i < size; ++i)
        crc = Portable::byte(crc, p[i]);
    return crc;
}

uint64_t checksum64(const void* data, size_t size) {
    return checksum<Native>(data, size);
}

uint64_t checksum64_portable(const void* data, size_t size) {
    return checksum<Portable>(data, size);
}

} // namespace mush::exchange
