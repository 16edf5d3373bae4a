#pragma once
// `mush-dem [config.ini...] [--key=value...]`: a standalone run in one output directory.
//   run.mode = generate : build a sample as the paper does (writes sample.h5)
//   run.mode = shear    : push-plate run from run.input (a sample.h5), from a fresh generation
//                         when run.input is empty, or continued from `restart=<snapshot>`.
namespace mush::dem::app {
int run_command(int argc, char** argv);
}
