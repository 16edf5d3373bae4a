// libFuzzer harness: the LBM checkpoint reader (mush::lbm::Solver::read_checkpoint) on
// well-formed HDF5 files: a good 8 x 6 checkpoint (tests/fuzz/base/checkpoint.h5) edited as the
// input says (h5_edits.hpp), then one step and the health check of the restored solver.
#include "fuzz_file.hpp"
#include "h5_edits.hpp"
#include "lbm/solver.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    const std::string path = mush::fuzz::write_input(nullptr, 0, "-checkpoint-edits.h5");
    if (mush::fuzz::edited_copy(MUSH_FUZZ_BASE_DIR "/checkpoint.h5", path, data, size)) {
        try {
            mush::lbm::SolverParameters p;
            p.nx = 8;
            p.ny = 6;
            p.warn = [](const std::string&) {};
            mush::lbm::Solver s(p);
            s.read_checkpoint(path);
            s.step();
            s.check_health();
        } catch (const std::exception&) {
        }
    }
    ::unlink(path.c_str());
    return 0;
}
