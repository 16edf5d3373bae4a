// libFuzzer harness: the DEM snapshot reader (mush::dem::io::read_snapshot) on well-formed HDF5
// files: a good snapshot (tests/fuzz/base/snapshot.h5: walls, bonds, membrane) edited as the input
// says (h5_edits.hpp), then one step of the rebuilt simulation.
#include "fuzz_file.hpp"
#include "h5_edits.hpp"
#include "io/snapshot.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    const std::string path = mush::fuzz::write_input(nullptr, 0, "-snapshot-edits.h5");
    if (mush::fuzz::edited_copy(MUSH_FUZZ_BASE_DIR "/snapshot.h5", path, data, size)) {
        try {
            auto sim = mush::dem::io::read_snapshot(path);
            sim.step();
        } catch (const std::exception&) {
        }
    }
    ::unlink(path.c_str());
    return 0;
}
