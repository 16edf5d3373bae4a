#pragma once
// Measurement circles (PFC's "measure" logic, the paper's SI section 7): inside a circle of
// radius R_m,
//  - packing fraction: the exact area of every grain circle cut by the measurement circle's edge
//    (a circle-circle lens), minus the overlaps of touching circles and of the two circles of a
//    clump (each lens counted once, when its centre lies inside), over pi R_m^2;
//  - average stress (Love-Weber, compression positive, 2D so N/m):
//        sigma = -(1/A) sum_{bodies b with centroid inside} sum_{contacts c of b} (x_c - x_b) (x) f_c,b
//    symmetrised; p' = (s1 + s2)/2, q = (s1 - s2)/2 (and s1 - s2, the other 2D convention);
//  - void ratio e = (1 - f)/f.
#include "simulation.hpp"

#include <Eigen/Core>
#include <vector>

namespace mush::dem {

struct MeasurementResult {
    Vec2 center{0, 0};
    double radius = 0;
    double packing_fraction = 0;
    double void_ratio = 0;
    Eigen::Matrix2d stress = Eigen::Matrix2d::Zero(); // N/m
    double p_mean = 0;     // (s1 + s2)/2, N/m
    double q_half = 0;     // (s1 - s2)/2, N/m
    double q_full = 0;     // s1 - s2, N/m
    int bodies_inside = 0;
};

// Precomputed per-body contact moment sums, reusable for many circles of one state.
class Measurer {
  public:
    explicit Measurer(const Simulation& sim);
    MeasurementResult measure(const Vec2& center, double radius) const;

  private:
    const Simulation& sim_;
    std::vector<Eigen::Matrix2d> body_moment_;   // sum (x_c - x_b) (x) f on b, N m
    std::vector<ContactView> contacts_;
    // Cell grid over circle centres for fast lookup.
    double cell_ = 1, r_max_ = 0;
    Vec2 lo_{0, 0};
    int nx_ = 1, ny_ = 1;
    std::vector<int32_t> start_, items_;
    std::vector<int32_t> contact_start_, contact_items_;
    template <typename F>
    void for_circles_near(const Vec2& c, double reach, const std::vector<int32_t>& start,
                          const std::vector<int32_t>& items, F&& f) const;
    int cell_index(const Vec2& p) const;
};

} // namespace mush::dem
