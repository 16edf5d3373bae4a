// imaging.dic_sample14: DIC Challenge sample 14, L1 and L3 (sinusoidal u of 0.1 px amplitude whose
// period shrinks along x). For subsets 21..65 px: RMS error of the column-averaged u against the
// command, and the spatial resolution: the local period of the sinusoid where the measured
// amplitude first falls below 90% of the command (DIC Challenge 2.0 metric).
#include "common/error.hpp"
#include "dic/correlate.hpp"
#include "tiff/tiff_io.hpp"
#include "validation/cases.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace mush::analysis::validation_cases {
namespace {

struct Command {
    std::vector<double> u_l1, u_l3; // px, per pixel column x
};

Command read_command(const std::filesystem::path& p) {
    std::ifstream in(p);
    if (!in)
        throw InputError("cannot read '" + p.string() + "'");
    Command c;
    std::string line;
    std::getline(in, line); // header x_px,u_L1_px,exx_L1_microstrain,u_L3_px,exx_L3_microstrain
    while (std::getline(in, line)) {
        std::stringstream ss(line);
        std::string cell;
        std::vector<double> v;
        while (std::getline(ss, cell, ','))
            v.push_back(std::stod(cell));
        if (v.size() < 5)
            continue;
        c.u_l1.push_back(v[1]);
        c.u_l3.push_back(v[3]);
    }
    return c;
}

struct Sample14Result {
    double rms = 0;            // px, column-averaged u vs command
    double period90 = 0;       // px; < 0: amplitude stayed above 90% (value = -smallest period)
    double last_ratio = 0;     // amplitude ratio at the highest-frequency peak
};

Sample14Result evaluate(const DicField& f, const std::vector<double>& cmd) {
    const auto cols = column_mean_u(f);
    Sample14Result r;
    double s2 = 0;
    int n = 0;
    for (int i = 0; i < f.nx; ++i) {
        const int x = f.x(i);
        if (!std::isfinite(cols[i]) || x >= static_cast<int>(cmd.size()))
            continue;
        s2 += (cols[i] - cmd[x]) * (cols[i] - cmd[x]);
        ++n;
    }
    r.rms = n ? std::sqrt(s2 / n) : NAN;
    // Half-period segments between zero crossings of the command, in order of increasing
    // frequency. The amplitude ratio of a segment is the least-squares gain of measured against
    // command over its columns (robust to the noise of single columns).
    std::vector<int> zeros;
    for (size_t x = 1; x < cmd.size(); ++x)
        if ((cmd[x - 1] < 0) != (cmd[x] < 0) && std::fabs(cmd[x] - cmd[x - 1]) > 1e-6)
            zeros.push_back(static_cast<int>(x));
    r.period90 = 0;
    double smallest = 1e9;
    for (size_t k = 1; k < zeros.size(); ++k) {
        double mc = 0, cc = 0, peak = 0;
        for (int i = 0; i < f.nx; ++i) {
            const int x = f.x(i);
            if (x < zeros[k - 1] || x >= zeros[k] || !std::isfinite(cols[i]))
                continue;
            mc += cols[i] * cmd[x];
            cc += cmd[x] * cmd[x];
            peak = std::max(peak, std::fabs(cmd[x]));
        }
        if (cc <= 0 || peak < 0.09) // the sinusoid is still ramping up in the first segments
            continue;
        const double period = 2.0 * (zeros[k] - zeros[k - 1]);
        smallest = std::min(smallest, period);
        r.last_ratio = mc / cc;
        if (r.period90 == 0 && r.last_ratio < 0.9)
            r.period90 = period;
    }
    if (r.period90 == 0)
        r.period90 = -smallest;
    return r;
}

} // namespace

mush::validation::Case dic_sample14() {
    return {"imaging.dic_sample14",
            "DIC Challenge sample 14 L1/L3: u error and spatial resolution for subsets 21..65",
            [] {
                using mush::validation::Metric;
                const auto dir = data_dir("dic-challenge/sample14");
                const Image ref = read_tiff_image(dir / "Sample14 Reference.tif");
                const Image l1 = read_tiff_image(dir / "Sample14 L1 Amp0.1b.tif");
                const Image l3 = read_tiff_image(dir / "Sample14 L3 Amp0.1b.tif");
                const Command cmd = read_command(dir / "command_L1_L3.csv");
                mush::validation::CaseResult res;
                res.notes.push_back("subset  RMS_L1[px]  P90_L1[px]  RMS_L3[px]  P90_L3[px]  "
                                    "(P90 < 0: amplitude >= 90% down to period |P90|)");
                double prev_p90 = 0;
                bool monotone = true;
                Sample14Result first_l1{}, last_l3{};
                for (int subset : {21, 27, 35, 45, 55, 65}) {
                    DicSettings s;
                    s.subset = subset;
                    s.step = 8;
                    s.step_y = 20;
                    const Sample14Result a = evaluate(correlate(ref, l1, s), cmd.u_l1);
                    const Sample14Result b = evaluate(correlate(ref, l3, s), cmd.u_l3);
                    char line[200];
                    std::snprintf(line, sizeof line, "%6d  %10.5f  %10.0f  %10.5f  %10.0f", subset,
                                  a.rms, a.period90, b.rms, b.period90);
                    res.notes.push_back(line);
                    if (subset == 21)
                        first_l1 = a;
                    if (b.period90 > 0 && prev_p90 > 0 && b.period90 < prev_p90)
                        monotone = false;
                    if (b.period90 > 0)
                        prev_p90 = b.period90;
                    last_l3 = b;
                    if (subset == 65)
                        res.metrics.push_back(Metric::at_least(
                            "L3 subset 65: P90 / subset (resolution found)", b.period90 / 65.0,
                            1.0, "1"));
                }
                res.metrics.push_back(
                    Metric::at_most("L1 subset 21: RMS u error", first_l1.rms, 0.01, "px"));
                res.metrics.push_back(Metric::at_least(
                    "L1 subset 21: amplitude ratio at finest period", first_l1.last_ratio, 0.9,
                    "1"));
                res.metrics.push_back(Metric::at_least("L3: P90 grows with subset (1 = yes)",
                                                       monotone ? 1.0 : 0.0, 1.0, "1"));
                (void)last_l3;
                return res;
            }};
}

} // namespace mush::analysis::validation_cases
