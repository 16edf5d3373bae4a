// dem.generation.{A,B,C,D}: the paper's samples generated at scale 1 (Table 1 sizes) as the
// paper does it; grain count within 5% of Table 3 and packing fraction (5000 measurement circles
// of 20 d) within 0.01 of Table 3. F_0 is reported against Table 3 as well.
// To fit the 60 s budget of a validation case C and D compress for at most 50,000 steps (A and
// B, at their low stresses, for 400,000); the full settle to 1e-7 m/s is
// `mush-dem --sample.preset=X` (docs/dem.md).
#include "generate/paper_presets.hpp"
#include "generate/sample.hpp"
#include "validation/cases.hpp"

#include <cmath>
#include <cstdio>
#include <string>

namespace mush::dem::cases {

using mush::validation::CaseResult;
using mush::validation::Metric;

namespace {
mush::validation::Case generation_case(const PaperPreset& p) {
    return {std::string("dem.generation.") + p.name,
            std::string("sample ") + p.name + " at scale 1: grain count and packing fraction vs "
                                                "Table 3",
            [p] {
                SampleSpec s;
                s.width = p.width;
                s.height = p.height;
                s.mean_diameter = p.mean_d;
                s.min_diameter = p.min_d;
                s.max_diameter = p.max_d;
                s.density = p.density;
                s.target_packing = p.packing;
                s.friction_generation = p.friction_generation;
                s.rolling_generation = p.rolling_generation;
                s.target_stress = p.stress_generation;
                // A and B compress to 5 and 50 N/m, where the servo closes slowly: they get the
                // workflow's full budget (about 10 min each at scale 1 on one core) and are not
                // in ctest; C and D fit 50,000 steps.
                s.max_steps = p.stress_generation < 100 ? 400000 : 50000;
                GenerationReport r;
                generate_sample(s, r);
                CaseResult res;
                res.metrics.push_back(Metric::within("grains / Table 3", double(r.grains) / p.grains,
                                                     1.0, 0.05));
                res.metrics.push_back(Metric::within("packing fraction", r.packing_fraction,
                                                     p.packing, 0.01));
                char line[400];
                std::snprintf(line, sizeof line,
                              "F_0 = %.3g N (Table 3: %.3g N), U_0 = %.3g m, %d membrane grains, "
                              "%lld steps, settled %s, max speed %.3g m/s",
                              r.F0, p.F0, r.U0, r.membrane_grains, (long long)r.steps,
                              r.settled ? "yes" : "no (step budget)", r.max_speed);
                res.notes.push_back(line);
                res.notes.push_back("generation mu = " + std::to_string(p.friction_generation) +
                                    ", mu_r = " + std::to_string(p.rolling_generation) +
                                    ", stress " + std::to_string(p.stress_generation) + " N/m" +
                                    "; template shape error (symmetric difference) max " +
                                    std::to_string(r.max_template_shape_error));
                return res;
            }};
}
} // namespace

void add_generation_cases(mush::validation::Registry& r) {
    for (const auto& p : paper_presets)
        r.add(generation_case(p));
}

} // namespace mush::dem::cases
