#pragma once
// The paper's four samples (Tables 1 and 3) and this code's generation calibration for each,
// shared by mush-dem's `sample.preset` and the dem.generation validation cases.
//
// The generation friction, rolling resistance and target stress are not all in the paper: the
// paper compresses to 500 N/m. Two of Table 3's columns fix them per sample: the packing
// fraction f_S,pk^0 and F_0, the mean contact force at k_n,e of the generated overlaps (which
// scales with the generation stress). At 500 N/m A and B come out too dense (0.845 / 0.841) and
// too loaded (F_0 1.2e-8 N, where Table 3 has 0 and 2.52e-9 N): they are compressed only to the
// stress their F_0 implies (5 and 50 N/m), with the friction that then gives their packing
// (scale 1: A 0.775, F_0 2.4e-10 N; B 0.809, F_0 2.47e-9 N; docs/dem.md). C and D: 500 N/m,
// D with friction 0.05 (0.9194; at 0.1 it was 0.9103, 0.0097 short of Table 3).
#include <array>

namespace mush::dem {

struct PaperPreset {
    char name;
    double width, height;             // m, Table 1
    double mean_d, min_d, max_d;      // m, Table 1 (mean) and Table 3 (range)
    double density;                   // kg/m^3, Table 3
    double packing;                   // f_S,pk^0, Table 3
    double F0;                        // N, Table 3
    int grains;                       // Table 3
    double friction_generation, rolling_generation; // this code's calibration
    double stress_generation;         // N/m, this code's calibration (paper: 500)
};

inline constexpr std::array<PaperPreset, 4> paper_presets = {{
    {'A', 10e-3, 5e-3, 80e-6, 64e-6, 105e-6, 2643, 0.78, 0.0, 7907, 0.7, 0.3, 5},
    {'B', 10e-3, 10e-3, 120e-6, 91e-6, 165e-6, 2658, 0.81, 2.52e-9, 7054, 0.5, 0.1, 50},
    {'C', 7.5e-3, 10e-3, 130e-6, 110e-6, 164e-6, 2620, 0.89, 1.64e-8, 5224, 0.3, 0.0, 500},
    {'D', 10e-3, 10e-3, 120e-6, 90e-6, 160e-6, 2625, 0.92, 3.24e-8, 8328, 0.05, 0.0, 500},
}};

} // namespace mush::dem
