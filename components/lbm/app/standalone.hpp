#pragma once
// The standalone mush-lbm run (INI-driven): channel, cylinder, periodic disk array (solid fraction
// from a formula or an HDF5 file) and moving disk; HDF5 + XDMF fields, summary.json, series plot,
// log.txt in one run directory.
namespace mush::lbm::app {

int standalone_command(int argc, char** argv);
int validate_command(int argc, char** argv);

} // namespace mush::lbm::app
