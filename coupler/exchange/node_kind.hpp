#pragma once
// Lattice node kinds as they travel in the exchange dataset `node_kind` [ny, nx] (uint8).
// The coupler builds them from the DEM state (membrane polygon, walls, push plate); the LBM obeys.
#include <cstdint>

namespace mush::exchange {

enum class NodeKind : uint8_t {
    Liquid = 0,             // plain fluid node (solid_fraction is 0 there)
    PartiallySaturated = 1, // fluid node with solid_fraction in (0, 1] and solid_velocity (PSM)
    SolidZone = 2,          // outside the membrane: no flow, excluded from liquid statistics
    FixedWall = 3,          // bounce-back wall at rest
    MovingWall = 4, // bounce-back wall moving with solid_velocity at that node (push plate,
                    // the solid zone's rim under coupling.solid_zone_moves)
};

inline constexpr uint8_t node_kind_count = 5;

// A node that carries liquid: plain or partially saturated.
inline constexpr bool carries_liquid(uint8_t kind) {
    return kind == static_cast<uint8_t>(NodeKind::Liquid) ||
           kind == static_cast<uint8_t>(NodeKind::PartiallySaturated);
}
inline constexpr bool carries_liquid(NodeKind kind) {
    return carries_liquid(static_cast<uint8_t>(kind));
}

} // namespace mush::exchange
