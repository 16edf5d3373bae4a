#pragma once
// Grains to lattice and back (Cook et al. 2004 as the paper uses it):
//  - to_lattice: per node the solid fraction covered by the circles shrunk by the hydrodynamic
//    radius factor (exact circle-square areas, summed over circles and clipped at 1), the
//    area-weighted rigid-body velocity v + omega x r at the node, and node kinds (solid zone
//    outside the membrane polygon, moving walls).
//  - to_bodies: each partially saturated node's hydrodynamic force is shared among the circles
//    covering it in proportion to their area there, and summed per body as a force and a torque
//    about the body's centroid. Forces on solid-zone and wall nodes are not the grains': the
//    solid zone outside the membrane "has no effect on the DEM simulation of the grains" (the
//    paper, section 2.5), and walls are the DEM's own.
// The contributions of every circle to every node are kept from to_lattice, so to_bodies is the
// exact transpose of the mapping: momentum given to the liquid is momentum taken from the grains.
// The areas are computed in parallel into fixed slots; every sum over circles (per node, per
// body) runs in circle order, so the result is bitwise the same whatever the thread count.
#include "exchange/message.hpp"
#include "lattice_geometry.hpp"

#include <cstdint>
#include <vector>

namespace mush::coupler {

struct MappingOptions {
    double hydrodynamic_radius = 0.8; // factor on circle radii seen by the liquid
    bool solid_zone_outside_membrane = true;
    bool walls_as_nodes = true; // mark nodes on wall segments as (moving) walls
    // The solid zone's rim (its nodes next to the liquid) moves with the nearest membrane grain:
    // moving bounce-back nodes at that grain's velocity, so that the liquid inside can move with
    // the sample. Off, the paper's: a zone at rest, which the membrane moves only by converting
    // nodes, so the liquid is left behind when the whole sample is pushed along.
    bool solid_zone_moves = false;
};

class Mapping {
  public:
    Mapping(LatticeGeometry g, MappingOptions o);
    // dem_state -> lbm_input (its datasets are overwritten).
    void to_lattice(const exchange::Message& dem_state, exchange::Message& lbm_input);
    // lbm_output -> dem_input, for the bodies of the last to_lattice.
    void to_bodies(const exchange::Message& lbm_output, exchange::Message& dem_input);
    const LatticeGeometry& geometry() const { return g_; }

  private:
    // A circle's bounding box of cells; its areas lie in area_[first_[c]...] row by row.
    struct Box {
        double cx, cy, r; // m, the shrunk circle
        long i0, i1, j0, j1;
        uint32_t body;
    };
    LatticeGeometry g_;
    MappingOptions o_;
    std::vector<Box> boxes_;        // per circle, from the last to_lattice
    std::vector<size_t> first_;     // per circle, offset of its cells in area_
    std::vector<double> area_;      // m^2 of each circle inside each cell of its box
    std::vector<double> node_area_; // total solid area per node (before clipping)
    std::vector<uint8_t> kind_;     // node kinds of the last to_lattice
    std::vector<double> body_x_, body_y_;     // m, centroids of the last to_lattice
    std::vector<double> body_cos_, body_sin_; // of the bodies' angles
    std::vector<double> node_x_, node_y_;     // m, g_.node_x(i), g_.node_y(j)
    std::vector<double> edge_x_, edge_y_;     // m, the cells' edges: node_x(i) - dx / 2, i <= nx
    // The membrane polygon's edges (by their second vertex) that may cross each row:
    // row_edges_[edge_rows_[j] .. edge_rows_[j + 1]).
    std::vector<size_t> edge_rows_;
    std::vector<uint32_t> row_edges_;
    std::vector<double> circle_load_; // per circle: force x, y (N), torque (N m) of to_bodies
    // MappingOptions::solid_zone_moves: rim nodes get the velocity of the nearest membrane body.
    // outside_membrane: the kinds right after the membrane's solid zone was marked.
    void move_solid_zone_rim(const std::vector<int64_t>& membrane, const std::vector<double>& pos,
                             const std::vector<double>& vel,
                             const std::vector<uint8_t>& outside_membrane,
                             std::vector<uint8_t>& kind, std::vector<double>& usol) const;
    size_t n_bodies_ = 0;
};

// True when (x, y) lies inside the closed polygon (even-odd rule).
bool point_in_polygon(double x, double y, const std::vector<double>& px,
                      const std::vector<double>& py);

} // namespace mush::coupler
