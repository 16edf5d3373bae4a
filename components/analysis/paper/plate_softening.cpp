#include "paper/plate_softening.hpp"

#include "common/error.hpp"

#include <cmath>
#include <limits>
#include <vector>

namespace mush::analysis::paper {

std::optional<PlateSoftening> plate_softening(std::span<const double> u, std::span<const double> s,
                                              double window_d, double skip_d) {
    if (!(window_d > 0) || !(skip_d >= 0))
        throw InputError("plate_softening: window " + std::to_string(window_d) + " d and skip " +
                         std::to_string(skip_d) + " d; expected a window > 0 and a skip >= 0");
    if (u.size() != s.size())
        throw InputError("plate_softening: " + std::to_string(u.size()) + " displacements for " +
                         std::to_string(s.size()) + " stresses");
    const size_t n = u.size();
    if (n < 2 || u.back() < skip_d + 1.0)
        return std::nullopt;
    // Centred running mean over [u - w/2, u + w/2], two pointers over the ascending travel.
    std::vector<double> mean(n);
    size_t lo = 0, hi = 0;
    double sum = 0;
    for (size_t i = 0; i < n; ++i) {
        while (hi < n && u[hi] <= u[i] + 0.5 * window_d)
            sum += s[hi++];
        while (u[lo] < u[i] - 0.5 * window_d)
            sum -= s[lo++];
        mean[i] = sum / double(hi - lo);
    }
    size_t first = 0;
    while (first + 1 < n && u[first] < skip_d)
        ++first;
    size_t imax = first;
    for (size_t i = first; i < n; ++i)
        if (mean[i] > mean[imax])
            imax = i;
    PlateSoftening r;
    r.peak_N_m = mean[imax];
    r.peak_at_d = u[imax];
    r.travel_d = u.back();
    double last = 0;
    size_t count = 0;
    for (size_t i = 0; i < n; ++i)
        if (u[i] >= u.back() - 1.0) {
            last += s[i];
            ++count;
        }
    r.last_d_mean_N_m = last / double(count);
    // Bin k is [skip_d + k w, skip_d + (k + 1) w); an empty one (a gap in the series) is NaN and
    // no second difference spans it.
    std::vector<double> bins;
    size_t next = first;
    for (size_t k = 0; skip_d + double(k + 1) * window_d <= u.back() + 1e-9; ++k) {
        const double a = skip_d + double(k) * window_d, b = a + window_d;
        double bin_sum = 0;
        size_t bin_count = 0;
        for (; next < n && u[next] < b; ++next)
            if (u[next] >= a) {
                bin_sum += s[next];
                ++bin_count;
            }
        bins.push_back(bin_count > 0 ? bin_sum / double(bin_count)
                                     : std::numeric_limits<double>::quiet_NaN());
    }
    // Second differences: a straight rise or fall cancels, and for independent bins of sd sigma
    // each has variance 6 sigma^2.
    double squared_differences = 0;
    size_t terms = 0;
    for (size_t k = 2; k < bins.size(); ++k) {
        const double second = bins[k] - 2.0 * bins[k - 1] + bins[k - 2];
        if (std::isfinite(second)) {
            squared_differences += second * second;
            ++terms;
        }
    }
    if (terms > 0)
        r.window_noise_N_m = std::sqrt(squared_differences / (6.0 * double(terms)));
    // The start's edge: the running mean in the half window before skip_d is as high as the
    // peak (not one sample: on a noisy curve a bump just past skip_d hid a falling start).
    for (size_t i = 0; i < first; ++i)
        if (u[i] >= skip_d - 0.5 * window_d && mean[i] >= mean[imax])
            r.peak_in_startup = true;
    r.softens = !r.peak_in_startup && r.peak_at_d < 0.75 * r.travel_d &&
                r.last_d_mean_N_m < 0.9 * r.peak_N_m;
    return r;
}

} // namespace mush::analysis::paper
