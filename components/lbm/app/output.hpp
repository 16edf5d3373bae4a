#pragma once
// Field output of a standalone run: one HDF5 file per output step (fields_NNNNNNNN.h5, written
// under a temporary name and renamed), and lbm.xmf, the temporal XDMF collection over all of them
// that ParaView opens. Datasets (row-major [ny, nx], SI, each with a `units` attribute): density,
// velocity [ny, nx, 2], pressure_change, solid_fraction, node_kind, hydro_force [ny, nx, 2].
#include "common/xdmf.hpp"
#include "lbm/solver.hpp"

#include <filesystem>
#include <string>

namespace mush::lbm::app {

class FieldWriter {
  public:
    explicit FieldWriter(std::filesystem::path dir) : dir_(std::move(dir)), xmf_("lbm") {}
    // Writes the solver's fields at its current step and rewrites lbm.xmf. Returns the file name.
    std::string write(const Solver& s);

  private:
    std::filesystem::path dir_;
    xdmf::Collection xmf_;
};

} // namespace mush::lbm::app
