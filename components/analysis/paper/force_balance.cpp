#include "paper/force_balance.hpp"

#include <algorithm>
#include <cmath>

namespace mush::analysis::paper {

std::optional<ForceBalance> force_balance(const TimeSeries& ts, double d_mean_m, double bin_d) {
    for (const char* c : {"plate_displacement_m", "plate_fy_N", "membrane_fy_N",
                          "other_walls_fy_N", "liquid_fy_N"})
        if (!ts.has(c))
            return std::nullopt;
    if (!(d_mean_m > 0) || !(bin_d > 0) || ts.rows() == 0)
        return std::nullopt;
    const auto& u = ts.at("plate_displacement_m");
    const std::vector<double>* f[4] = {&ts.at("plate_fy_N"), &ts.at("membrane_fy_N"),
                                       &ts.at("other_walls_fy_N"), &ts.at("liquid_fy_N")};
    const double travel_d = *std::max_element(u.begin(), u.end()) / d_mean_m;
    if (!(travel_d > 0))
        return std::nullopt;
    ForceBalance b;
    const size_t bins = size_t(std::ceil(travel_d / bin_d));
    std::vector<double> sum[4];
    std::vector<long> n(bins, 0);
    for (auto& s : sum)
        s.assign(bins, 0.0);
    double late[4] = {0, 0, 0, 0};
    long late_n = 0;
    for (size_t k = 0; k < u.size(); ++k) {
        const double ud = u[k] / d_mean_m;
        if (ud < 0)
            continue;
        const size_t i = std::min(bins - 1, size_t(ud / bin_d));
        ++n[i];
        for (int c = 0; c < 4; ++c)
            sum[c][i] += (*f[c])[k];
        if (ud >= 0.5 * travel_d) {
            ++late_n;
            for (int c = 0; c < 4; ++c)
                late[c] += (*f[c])[k];
        }
    }
    for (size_t i = 0; i < bins; ++i) {
        if (n[i] == 0)
            continue;
        b.u_over_d.push_back((double(i) + 0.5) * bin_d);
        b.plate_N.push_back(sum[0][i] / double(n[i]));
        b.membrane_N.push_back(sum[1][i] / double(n[i]));
        b.walls_N.push_back(sum[2][i] / double(n[i]));
        b.liquid_N.push_back(sum[3][i] / double(n[i]));
    }
    if (late_n == 0 || !(late[0] > 0))
        return std::nullopt;
    b.late_plate_N = late[0] / double(late_n);
    // + 0.0: a reaction that is exactly zero (no other walls) reads 0, not -0.
    b.share_membrane = -late[1] / late[0] + 0.0;
    b.share_walls = -late[2] / late[0] + 0.0;
    b.share_liquid = -late[3] / late[0] + 0.0;
    b.imbalance = (late[0] + late[1] + late[2] + late[3]) / late[0];
    return b;
}

} // namespace mush::analysis::paper
