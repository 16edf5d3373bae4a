#include "checksum.hpp"

#include <cstring>

namespace mush::exchange {

namespace {
constexpr uint64_t P1 = 0x9E3779B185EBCA87ULL;
constexpr uint64_t P2 = 0xC2B2AE3D27D4EB4FULL;
constexpr uint64_t P3 = 0x165667B19E3779F9ULL;

inline uint64_t rotl(uint64_t x, int r) {
    return (x << r) | (x >> (64 - r));
}
inline uint64_t lane(uint64_t acc, uint64_t word) {
    return rotl(acc + word * P2, 31) * P1;
}
inline uint64_t load(const unsigned char* p) {
    uint64_t v;
    std::memcpy(&v, p, 8);
    return v;
}
} // namespace

uint64_t checksum64(const void* data, size_t size) {
    const auto* p = static_cast<const unsigned char*>(data);
    uint64_t a = P1 + P2, b = P2, c = 0, d = 0 - P1;
    size_t i = 0;
    for (; i + 32 <= size; i += 32) {
        a = lane(a, load(p + i));
        b = lane(b, load(p + i + 8));
        c = lane(c, load(p + i + 16));
        d = lane(d, load(p + i + 24));
    }
    uint64_t h = rotl(a, 1) + rotl(b, 7) + rotl(c, 12) + rotl(d, 18) + size;
    for (; i + 8 <= size; i += 8)
        h = rotl(h ^ lane(0, load(p + i)), 27) * P1 + P3;
    for (; i < size; ++i)
        h = rotl(h ^ (p[i] * P3), 11) * P1;
    h ^= h >> 33;
    h *= P2;
    h ^= h >> 29;
    h *= P3;
    h ^= h >> 32;
    return h;
}

} // namespace mush::exchange
