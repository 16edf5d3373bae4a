#pragma once
// Cell-list search for circle pairs closer than their radii plus a Verlet skin. The pairs of
// circles of one body are skipped (a clump is rigid). The result is sorted by (i, j), i < j, so
// contact history can be merged from the previous list and the order never depends on threads.
#include "body/bodies.hpp"

#include <cstdint>
#include <vector>

namespace mush::dem {

struct CirclePair {
    int32_t i, j;
    uint64_t key() const { return (uint64_t(uint32_t(i)) << 32) | uint32_t(j); }
};

std::vector<CirclePair> find_circle_pairs(const Circles& circles, double skin);

} // namespace mush::dem
