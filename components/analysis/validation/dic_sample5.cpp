// imaging.dic_sample5: SEM DIC Challenge sample 5, rigid shift of 0.10 px (noise N2), subset 35,
// step 25. The error of the column-averaged u against the imposed 0.10 px, compared with DICe's
// own regression on the same images and settings (mean +0.0052, RMS 0.0068, max 0.014 px).
#include "dic/correlate.hpp"
#include "tiff/tiff_io.hpp"
#include "validation/cases.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace mush::analysis::validation_cases {

mush::validation::Case dic_sample5() {
    return {"imaging.dic_sample5",
            "DIC Challenge sample 5, 0.10 px shift: column-averaged u error vs DICe",
            [] {
                using mush::validation::Metric;
                const auto dir = data_dir("dic-challenge/sample5");
                const Image ref = read_tiff_image(dir / "Sample5 Reference.tif");
                const Image def = read_tiff_image(dir / "Sample5-001 X0.10 Y0.10 N2 C100 R20.tif");
                DicSettings s;
                s.subset = 35;
                s.step = 25;
                DicStats st;
                const DicField f = correlate(ref, def, s, &st);
                const auto cols = column_mean_u(f);
                double sum = 0, sum2 = 0, mx = 0, vsum = 0;
                int n = 0;
                for (double c : cols)
                    if (std::isfinite(c)) {
                        const double e = c - 0.10;
                        sum += e;
                        sum2 += e * e;
                        mx = std::max(mx, std::fabs(e));
                        ++n;
                    }
                size_t nv = 0;
                for (size_t k = 0; k < f.size(); ++k)
                    if (f.valid(k)) {
                        vsum += f.v[k];
                        ++nv;
                    }
                mush::validation::CaseResult r;
                const double mean = n ? sum / n : NAN, rms = n ? std::sqrt(sum2 / n) : NAN;
                r.metrics.push_back(Metric::at_most("|mean error u| (DICe 0.0052)",
                                                    std::fabs(mean), 0.0052, "px"));
                r.metrics.push_back(Metric::at_most("RMS error u (DICe 0.0068)", rms, 0.0068, "px"));
                r.metrics.push_back(Metric::at_most("max error u (DICe 0.014)", mx, 0.014, "px"));
                r.metrics.push_back(
                    Metric::at_least("valid points", double(st.valid), double(st.points), "1"));
                char b[256];
                std::snprintf(b, sizeof b,
                              "signed mean error %+.5f px; goal RMS < 0.003 px; mean v %.5f px "
                              "(imposed 0.10); %zu points, %d columns, %.2f iterations/point",
                              mean, nv ? vsum / nv : NAN, st.points, n, st.mean_iterations);
                r.notes.push_back(b);
                return r;
            }};
}

} // namespace mush::analysis::validation_cases
