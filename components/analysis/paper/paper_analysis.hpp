#pragma once
// The stress-deformation analysis of Section 3.3 (Fig. 13) and the maps of Figs. 1f, 11, 12 from
// one run directory. compute: analyse_run(); write: write_paper_report() (paper_report.hpp).
//
// Measurement circles (Fig. 13d): diameter 20 d, their lowest point 1.5 d above the plate front;
// black: centred horizontally on the plate's middle, blue: on the plate's right end (its top-right
// corner). By default they move up with the plate front (the gap stays 1.5 d): the paper states
// the gap as a property of the set-up, the black circle's void ratio stays within a few hundredths
// over 10 d of travel (a fixed circle would have the plate 8.5 d inside it, a solid region that is
// neither grain nor pore), and the text follows "the region in front of the push plate". Fixed
// circles (placed at u_y = 0) are an option.
#include "common/run_directory.hpp"
#include "paper/assembly_area.hpp"
#include "paper/critical_state_fit.hpp"
#include "paper/force_balance.hpp"
#include "paper/run_inputs.hpp"

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

namespace mush::analysis::paper {

struct PaperSettings {
    double circle_diameter_d = 20; // measurement circle diameter / d
    double gap_d = 1.5;            // gap between circle and plate front / d
    bool circles_follow_plate = true;
    double steady_from_fraction = 0.5;   // critical-state fits use u_y >= this * final u_y
    std::vector<double> map_at_d{5, 11}; // maps at these u_y / d (when reached) and at the end
    double mean_diameter_m = 0;          // 0: from dem/summary.json (mean_diameter_m)
    // q in every headline figure (peak_q, final_q, M_fit, the q-p' plot): the deviator s1 - s2
    // of critical-state soil mechanics (the paper's reference [22]), or the Mohr radius
    // (s1 - s2)/2. Both are always written to dem_series.dat and M_fit_q_full / M_fit_q_half.
    bool q_deviator = true;
};

struct CircleReading {
    double cx = 0, cy = 0;         // m
    double p = 0;                  // p' = (s1 + s2)/2, N/m (compression positive)
    double q_half = 0, q_full = 0; // (s1 - s2)/2 and s1 - s2, N/m
    double q(bool deviator) const { return deviator ? q_full : q_half; }
    double packing_fraction = 0, void_ratio = 0;
    int bodies = 0;
    bool inside_assembly = true; // the whole circle lies inside the membrane polygon
    // Its share inside the polygon (1 when inside_assembly); the figures above are of that part.
    double inside_fraction = 1;
    Eigen::Matrix2d stress = Eigen::Matrix2d::Zero();
};

struct DemRow {
    long step = 0;
    double time_s = 0, u_y_m = 0, u_over_d = 0;
    bool has_plate = false;
    double plate_stress_N_m = 0; // from the snapshot's grain-plate contacts
    double plate_y_front_m = 0;
    AssemblyArea area;
    double eps_vol = 0; // Eq. 12
    CircleReading black, blue;
    size_t contacts = 0;
    std::string file; // the state's HDF5 file (full path)
};

struct LiquidRow {
    long step = 0;
    double time_s = 0, u_y_m = 0, u_over_d = 0;
    double mean_dp_Pa = 0; // Eq. 13
    long nodes = 0;
    double min_dp_Pa = 0, max_dp_Pa = 0; // over the same nodes
    std::string file;
};

struct PaperResult {
    RunInputs inputs;
    PaperSettings settings;
    double d_mean_m = 0;
    double plate_speed_m_s = 0;
    double plate_y_start_m = 0;
    double plate_x_left_m = 0, plate_x_right_m = 0;
    double area_initial_m2 = 0;
    size_t grains = 0;
    std::vector<DemRow> dem;                    // u_y = 0 (sample) first, then every snapshot
    std::vector<std::vector<Point2>> membranes; // parallel to dem: membrane polygon, m
    std::vector<LiquidRow> liquid;              // empty for a DEM-only run
    // Critical state (late, steady part), q = (s1 - s2)/2 and q = s1 - s2.
    std::optional<ThroughOriginFit> M_half, M_full;
    // The same fit per circle, in the settings' convention (the two circles can sit at
    // different stress ratios: pooled, their difference reads as scatter).
    std::optional<ThroughOriginFit> M_black, M_blue;
    // The fit in the settings' convention (settings.q_deviator).
    const std::optional<ThroughOriginFit>& M() const {
        return settings.q_deviator ? M_full : M_half;
    }
    std::optional<LogLinearFit> csl;
    // What holds the sample against the plate (empty when the time series lacks the force
    // columns).
    std::optional<ForceBalance> force_balance;
    std::vector<std::string> notes; // what was skipped and why
    double wall_s_dem = 0, wall_s_liquid = 0;
};

// The stress convention of the headline q (both are written to dem_series.dat).
std::string q_convention(bool deviator);

// Reads every state and field (OpenMP over snapshots and fields; HDF5 reads serialised).
// Progress and notes go to `log` when given.
PaperResult analyse_run(const RunInputs& in, const PaperSettings& s, Log* log = nullptr);

// Membrane polygon at time t, interpolated vertex by vertex between the two snapshots that
// bracket t (nearest one if the chains differ). `rows` and `polygons` are parallel.
std::vector<Point2> membrane_at(const std::vector<DemRow>& rows,
                                const std::vector<std::vector<Point2>>& polygons, double t);

} // namespace mush::analysis::paper
