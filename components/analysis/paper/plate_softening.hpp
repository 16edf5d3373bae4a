#pragma once
// Whether the plate stress of Fig. 13a peaks and then softens (the paper's C and D) or rises
// without a peak (A and B), measured on mush-dem's dense time series. The raw series is noisy
// (single contacts), so the peak is that of a running mean; the first diameter of travel is
// skipped (the plate settling against a pre-stressed pack); the end is the mean over the last
// diameter, not a single window, because one late contact event moves a short window by several
// percent. tests/workflows/test_paper_cases.cpp asserts it on the CI's runs, read from
// summary.json.
#include <optional>
#include <span>

namespace mush::analysis::paper {

struct PlateSoftening {
    double peak_N_m = 0;        // maximum of the running mean from skip_d on (N/m)
    double peak_at_d = 0;       // where it lies (plate travel in mean diameters)
    double last_d_mean_N_m = 0; // mean plate stress over the last diameter of travel (N/m)
    double travel_d = 0;        // the whole travel (mean diameters)
    // The noise of one window-wide mean (N/m): window_d-wide bins from skip_d on, their standard
    // deviation estimated from their second differences (a straight rise or fall cancels; a
    // bend, as at a peak, adds to it). It takes the bins as independent, so it reads low on noise
    // correlated across them (AR(1) of 4.1%, correlation 0.25 d: 2.3% against a 0.5 d mean's
    // 3.1%), and sqrt of the pooled variance reads about 3% low with 18 bins. The criterion below
    // does not use it; it says how far the peak's drop to the last diameter stands above noise
    // (docs/analysis-paper.md has what flat noisy curves give). Empty with fewer than 3 bins.
    std::optional<double> window_noise_N_m;
    // The running mean somewhere in the half window before skip_d is as high as the peak: the
    // curve was still falling from a maximum inside the skipped start, so what the search found
    // is the window's edge, not a peak (a start-up transient that decays, or a maximum before
    // skip_d, which the criterion cannot tell apart).
    bool peak_in_startup = false;
    // The peak is not the start's edge, lies before 3/4 of the travel, and the last diameter is
    // more than 10% below it.
    bool softens = false;
};

// u_over_d ascending; stress in N/m, one value per u_over_d. Empty when the travel does not go
// beyond skip_d + 1 diameter (nothing to judge). window_d: the running mean's full width.
std::optional<PlateSoftening> plate_softening(std::span<const double> u_over_d,
                                              std::span<const double> stress_N_m,
                                              double window_d = 0.5, double skip_d = 1.0);

} // namespace mush::analysis::paper
