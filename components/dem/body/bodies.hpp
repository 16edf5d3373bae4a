#pragma once
// The state of the rigid bodies (clumps) and of the circles they are made of, as plain arrays
// (structure of arrays: the force loop reads positions only, the integrator reads everything).
#include "body/vec2.hpp"

#include <cstdint>
#include <vector>

namespace mush::dem {

// What a body is for: a bulk grain or a grain bonded into the membrane around the sample.
enum class BodyGroup : uint8_t { Grain = 0, Membrane = 1 };

struct Bodies {
    std::vector<int64_t> id;             // persistent id (stable across restarts)
    std::vector<Vec2> position;          // m, centroid
    std::vector<double> angle;           // rad, body frame to world
    std::vector<Vec2> velocity;          // m/s (central difference: at t - dt/2 between steps)
    std::vector<double> angular_velocity; // rad/s
    std::vector<double> mass;            // kg = density * union area * thickness
    std::vector<double> inertia;         // kg m^2 about the centroid (out-of-plane axis)
    std::vector<BodyGroup> group;
    std::vector<int32_t> circle_begin{0}; // circles of body b: [circle_begin[b], circle_begin[b+1])

    size_t size() const { return position.size(); }
};

struct Circles {
    std::vector<int32_t> body;    // owning body index
    std::vector<Vec2> offset;     // m, centre in the body frame (relative to the centroid)
    std::vector<double> radius;   // m
    std::vector<Vec2> position;   // m, centre in the world (derived from the body pose)

    size_t size() const { return body.size(); }
};

} // namespace mush::dem
