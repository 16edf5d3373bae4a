// The body of the row sweep, included once per instruction set by sweep_<isa>.cpp with
// MUSH_LBM_ISA and MUSH_LBM_SWEEP_NAME defined (no include guard on purpose).
#include "lbm/collision/bgk.hpp"
#include "lbm/collision/mrt.hpp"
#include "lbm/collision/trt.hpp"
#include "lbm/kernel.hpp"

#include "common/index_loops.hpp"

namespace mush::lbm {

namespace {
template <class C, bool kInc>
void sweep_with(const C& col, const SweepSetup& s) {
    const KernelArrays& a = s.arrays;
    const long stride = a.stride;
    const SolidOperator op = s.solid_operator;
    const bool force = s.force;
    for_each_index(s.ny, s.parallel, [&](int64_t y) {
        // interior index m = p - ((y + 1) stride + 1) + y nx
        const long shift = -((y + 1) * stride + 1) + y * s.nx;
        for (uint32_t r = s.row_first_run[y]; r < s.row_first_run[y + 1]; ++r) {
            const SweepRun& run = s.runs[r];
            const size_t p0 = run.p0, p1 = run.p1;
            using O = SolidOperator;
            if (!run.psm) {
                if (force)
                    stream_collide_run<C, false, true, O::Original, kInc>(col, a, p0, p1, shift);
                else
                    stream_collide_run<C, false, false, O::Original, kInc>(col, a, p0, p1, shift);
            } else if (op == O::Original) {
                if (force)
                    stream_collide_run<C, true, true, O::Original, kInc>(col, a, p0, p1, shift);
                else
                    stream_collide_run<C, true, false, O::Original, kInc>(col, a, p0, p1, shift);
            } else if (op == O::Superposition) {
                if (force)
                    stream_collide_run<C, true, true, O::Superposition, kInc>(col, a, p0, p1,
                                                                               shift);
                else
                    stream_collide_run<C, true, false, O::Superposition, kInc>(col, a, p0, p1,
                                                                                shift);
            } else {
                if (force)
                    stream_collide_run<C, true, true, O::Modified, kInc>(col, a, p0, p1, shift);
                else
                    stream_collide_run<C, true, false, O::Modified, kInc>(col, a, p0, p1, shift);
            }
        }
    });
}

template <class C>
void sweep_model(const C& col, const SweepSetup& s) {
    if (s.incompressible)
        sweep_with<C, true>(col, s);
    else
        sweep_with<C, false>(col, s);
}
} // namespace

void MUSH_LBM_SWEEP_NAME(const SweepSetup& s) {
    if (s.mrt)
        sweep_model(MrtCollision::from_tau(s.tau, s.trt_magic, s.mrt_s_e, s.mrt_s_eps), s);
    else if (s.trt)
        sweep_model(TrtCollision::from_tau(s.tau, s.trt_magic), s);
    else
        sweep_model(BgkCollision::from_tau(s.tau), s);
}

} // namespace mush::lbm
