#pragma once
// Sample generation as the paper does it (section 2.4): grain templates from ellipses, random
// placement in a box, servo-controlled isotropic compression with the generation stiffness to
// the target 2D stress, settling until the largest grain speed is below a threshold; then the
// walls are deleted, the surface grains are bonded into the membrane, the shear-stage parameters
// (Table 3) replace the generation ones, and F_0, U_0 and the packing fraction are recorded.
#include "simulation.hpp"

#include <cstdint>
#include <functional>
#include <string>

namespace mush::dem {

struct SampleSpec {
    double width = 7.5e-3, height = 10e-3;  // m, sample size (Table 1)
    double scale = 1;                       // linear scale of width and height
    double density = 2620;                  // kg/m^3
    double mean_diameter = 130e-6;          // m, equivalent diameter (Table 1)
    double min_diameter = 110e-6, max_diameter = 164e-6; // m (Table 3)
    double aspect_min = 1.0, aspect_max = 1.6;           // major/minor of the ellipses
    std::string ellipse_csv;                // measured "major,minor" (m); empty: distribution
    int measured_grains = 120, templates = 20;
    double target_packing = 0.89;           // f_S,pk^0 (Table 3): sets the grain count
    uint64_t seed = 1;
    // Grain size varying across the sample: a grain placed at x (0 at the left edge of the
    // placement box, BW at the right) is its template scaled by f = 1 + size_gradient (x/BW - 1/2),
    // from (1 - g/2) to (1 + g/2) left to right, with the number of grains per column ~ 1/f^2 so
    // that the packing stays uniform. Segregated casts have such gradients; 0: none (the paper).
    double size_gradient = 0;
    // Generation stage.
    double initial_packing = 0.45;          // packing of the random placement
    double kn_generation = 1e4;             // N/m
    double friction_generation = 0.1;       // mu during compression (controls the density)
    double rolling_generation = 0;          // mu_r during compression (loosens the pack)
    double target_stress = 500;             // N/m
    double settle_speed = 1e-7;             // m/s
    // Settled when this fraction of the grains is slower than settle_speed: a rattler (a grain
    // in a void, touching nothing) keeps whatever speed it had, since local damping acts on
    // the net force, and would hold the fastest-grain test off for the whole step budget.
    double settle_fraction = 0.99;
    double damping_generation = 0.7;        // PFC local damping during generation
    double dt_safety = 0.2;
    double servo_max_speed = 0.02;          // m/s
    int64_t max_steps = 400000;
    // Shear stage.
    Parameters shear;                       // Table 3 values; yield overlap and F_N are set here
    double yield_overlap_increment = 4e-7;  // m, U_y = U_0 + dU_y
    double membrane_force_fraction = 0.25;  // F_N = fraction * F_y
    // F_0, the mean contact force before deformation that sets U_0, U_y, F_y and F_N (Table 3
    // lists it per sample: the paper varies it with the solid fraction). < 0: measured as the
    // mean grain-grain contact force of the generated pack at k_n,e.
    double initial_contact_force = -1;      // N
    double membrane_gap = 0.1;              // grains within this many mean diameters of a wall
    int64_t relax_steps = 0;                // >0: settle again after the membrane is installed
    // Keep the compression box's left wall as a fixed wall of the shear stage (the paper's 71%
    // sample touched the cell's side wall at its left edge; the others had free surfaces).
    bool keep_left_wall = false;
    // Keep the box's top wall as a fixed wall: a sample held at its top, which the plate cannot
    // push along as a whole (an experiment on what holds the sample, docs/paper-cases.md).
    bool keep_top_wall = false;
    // Install the membrane on the generated pack at rest: its contacts (membrane-membrane and
    // membrane-grain, linear at k_n,mem) start from zero force at their generated overlap
    // instead of k_n,mem times it (docs/paper-cases.md). false: the overlap's force.
    bool membrane_stress_free = true;
    int measurement_circles = 5000;
    double measurement_diameter = 20;       // in mean diameters
};

struct GenerationReport {
    int grains = 0, circles = 0, membrane_grains = 0, bonds = 0;
    int membrane_contacts_installed = 0;    // contacts given a stress-free reference overlap
    int placement_box_growths = 0;          // 2% growths of the placement box (jammed draws)
    double mean_template_area = 0;          // m^2
    double max_template_shape_error = 0, mean_template_area_error = 0;
    double box_width = 0, box_height = 0;   // m, at the end of compression
    double wall_stress_min = 0, wall_stress_max = 0; // N/m
    double max_speed = 0;                   // m/s at the end of settling (grains and walls)
    double settle_speed = 0;                // m/s, the settle_fraction quantile of grain speeds
    bool settled = false;
    int64_t steps = 0;
    int64_t relax_steps = 0;                // steps of the optional post-membrane settle
    double F0 = 0, U0 = 0, Uy = 0, Fy = 0, FN = 0;
    double F0_measured = 0;                 // N, mean grain-grain contact force of the pack
    double packing_fraction = 0, packing_fraction_std = 0; // over the measurement circles
    double box_packing_fraction = 0;        // solid area / box area
    double measurement_diameter = 0;        // m
};

// progress(steps_done, max_steps) is called every few hundred steps.
Simulation generate_sample(const SampleSpec& spec, GenerationReport& report,
                           const std::function<void(const Simulation&, int64_t, int64_t)>& progress = {});

// The two stages of generate_sample: placement + servo compression + settling (walls kept, the
// generation contact laws in force), then membrane, shear-stage parameters, F_0 and packing.
Simulation compress_sample(const SampleSpec& spec, GenerationReport& report,
                           const std::function<void(const Simulation&, int64_t, int64_t)>& progress = {});
void finish_sample(Simulation& sim, const SampleSpec& spec, GenerationReport& report);

// F_0 = mean contact force magnitude between grains (no membrane circle), N.
double mean_grain_contact_force(const Simulation& sim);

} // namespace mush::dem
