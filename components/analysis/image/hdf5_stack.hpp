#pragma once
// Image stacks in HDF5, laid out for ParaView (one 2D dataset per frame, an .xmf beside the file)
// and carrying what a beamline file carries: pixel size, frame times, detector/source/sample
// metadata as SI attributes.
//
//   /images                  attrs: pixel_size [m], frame_count, bits_per_sample, metadata_json
//   /images/frame_000000     [ny, nx] uint16 counts (or float32), attrs time [s], label
//   /images/time             [n] s
//   /instrument/...          one attribute per numeric metadata key (SI, name says the unit)
//
// read_h5_stack also reads a plain 3D dataset [n, ny, nx] named by "FILE.h5:/path" (NeXus
// /entry/data/data and most beamline layouts).
#include "image/image.hpp"

#include <filesystem>
#include <string>

namespace mush::analysis {

// bits: 16 (uint16 counts, clamped) or 32 (float). Writes FILE and FILE's .xmf. Atomic.
void write_h5_stack(const std::filesystem::path& path, const ImageStack& stack, int bits = 16);

// `spec` is a path, optionally followed by ":/dataset" for a 3D dataset.
ImageStack read_h5_stack(const std::string& spec);

// Reads any supported stack by extension: .tif/.tiff (libtiff) or .h5/.hdf5 (optionally with
// ":/dataset"). InputError names the file and what is wrong.
ImageStack read_stack(const std::string& spec);
// One frame: the first frame of a stack.
Image read_image(const std::string& spec);

} // namespace mush::analysis
