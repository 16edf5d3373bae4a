// Random placement before compression: when a draw jams (no room left for the next grain), the
// placement box grows by 2% and placement goes on, instead of failing the run. The compression
// that follows makes the same pack as a placement that never jammed: same grains, same packing,
// same servo stress.
#include "generate/sample.hpp"

#include <catch2/catch.hpp>

using namespace mush::dem;

namespace {

// Solid area over the box's area at the end of compression.
double box_packing(const Simulation& sim, const SampleSpec& s, const GenerationReport& rep) {
    double solid = 0;
    for (size_t b = 0; b < sim.bodies().size(); ++b)
        solid += sim.bodies().mass[b] / (s.density * s.shear.thickness);
    return solid / (rep.box_width * rep.box_height);
}

SampleSpec spec_at(double initial_packing) {
    SampleSpec s;
    s.scale = 0.3;
    s.measurement_circles = 0;
    s.initial_packing = initial_packing;
    return s;
}

} // namespace

TEST_CASE("a jammed random placement grows its box and the compressed pack is unchanged") {
    GenerationReport loose, jammed;
    const Simulation a = compress_sample(spec_at(0.40), loose);
    // 0.6 is above what random sequential placement of two-circle clumps reaches (~0.5): it
    // has to jam, and it did fail before the box could grow.
    const Simulation b = compress_sample(spec_at(0.60), jammed);
    const double f_loose = box_packing(a, spec_at(0.40), loose);
    const double f_jammed = box_packing(b, spec_at(0.60), jammed);
    INFO("box growths " << jammed.placement_box_growths << ", packing " << f_jammed << " against "
                        << f_loose);
    CHECK(loose.placement_box_growths == 0);
    CHECK(jammed.placement_box_growths > 0);
    CHECK(jammed.grains == loose.grains);
    REQUIRE(jammed.settled);
    REQUIRE(loose.settled);
    // Same grains compressed to the same stress: the same packing within the scatter of two
    // random packs of ~300 grains (1%).
    CHECK(f_jammed == Approx(f_loose).epsilon(0.01));
    CHECK(jammed.wall_stress_min == Approx(loose.wall_stress_min).epsilon(0.02));
}
