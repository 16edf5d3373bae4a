// The body of the row sweep, included once per instruction set by sweep_<isa>.cpp with
// MUSH_LBM_ISA and MUSH_LBM_SWEEP_NAME defined (no include guard on purpose).
#include "lbm/collision/bgk.hpp"
#include "lbm/collision/trt.hpp"
#include "lbm/kernel.hpp"

namespace mush::lbm {

namespace {
template <class C>
void sweep_with(const C& col, const SweepSetup& s) {
    const KernelArrays& a = s.arrays;
    const long stride = a.stride;
    const SolidOperator op = s.solid_operator;
    const bool force = s.force;
#pragma omp parallel for schedule(static) if (s.parallel)
    for (long y = 0; y < s.ny; ++y) {
        // interior index m = p - ((y + 1) stride + 1) + y nx
        const long shift = -((y + 1) * stride + 1) + y * s.nx;
        for (uint32_t r = s.row_first_run[y]; r < s.row_first_run[y + 1]; ++r) {
            const SweepRun& run = s.runs[r];
            if (!run.psm) {
                if (force)
                    stream_collide_run<C, false, true, SolidOperator::Original>(col, a, run.p0,
                                                                              run.p1, shift);
                else
                    stream_collide_run<C, false, false, SolidOperator::Original>(col, a, run.p0,
                                                                               run.p1, shift);
                continue;
            }
            switch (op) {
            case SolidOperator::Original:
                if (force)
                    stream_collide_run<C, true, true, SolidOperator::Original>(col, a, run.p0,
                                                                             run.p1, shift);
                else
                    stream_collide_run<C, true, false, SolidOperator::Original>(col, a, run.p0,
                                                                              run.p1, shift);
                break;
            case SolidOperator::Superposition:
                if (force)
                    stream_collide_run<C, true, true, SolidOperator::Superposition>(
                        col, a, run.p0, run.p1, shift);
                else
                    stream_collide_run<C, true, false, SolidOperator::Superposition>(
                        col, a, run.p0, run.p1, shift);
                break;
            case SolidOperator::Modified:
                if (force)
                    stream_collide_run<C, true, true, SolidOperator::Modified>(col, a, run.p0,
                                                                             run.p1, shift);
                else
                    stream_collide_run<C, true, false, SolidOperator::Modified>(col, a, run.p0,
                                                                              run.p1, shift);
                break;
            }
        }
    }
}
} // namespace

void MUSH_LBM_SWEEP_NAME(const SweepSetup& s) {
    if (s.trt)
        sweep_with(TrtCollision::from_tau(s.tau, s.trt_magic), s);
    else
        sweep_with(BgkCollision::from_tau(s.tau), s);
}

} // namespace mush::lbm
