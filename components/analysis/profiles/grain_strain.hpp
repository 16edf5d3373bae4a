#pragma once
// Strains of a simulated grain assembly from triangles of grain centres (the DEM counterpart of
// DIC strains): a Delaunay triangulation of the reference centres (Bowyer-Watson), per triangle
// the deformation gradient F mapping its reference edges onto the current ones, the polar
// decomposition F = R U (rotation removed) and the Biot strain U - I; area strain det F - 1.
// Triangles with an edge longer than `max_edge_factor` (r_i + r_j) are dropped: they span pores
// or the assembly's concave boundary, not grain contacts.
#include "synth/grain_state.hpp"

#include <array>
#include <vector>

namespace mush::analysis {

struct TriangleStrain {
    std::array<int, 3> grains;  // indices into the grain state
    double cx = 0, cy = 0;      // m, reference centroid
    double area = 0;            // m^2, reference
    double exx = 0, eyy = 0, exy = 0; // Biot strain (tensor shear)
    double area_strain = 0;     // det F - 1 (the 2D volumetric strain)
};

// Delaunay triangles (counter-clockwise vertex indices) of the points.
std::vector<std::array<int, 3>> delaunay(const std::vector<double>& x, const std::vector<double>& y);

// `current` must hold the same grains in the same order as `reference`.
std::vector<TriangleStrain> grain_triangle_strains(const GrainState& reference,
                                                   const GrainState& current,
                                                   double max_edge_factor = 1.5);

} // namespace mush::analysis
