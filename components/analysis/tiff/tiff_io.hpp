#pragma once
// 8- and 16-bit (and 32-bit float) greyscale TIFF images and multi-page stacks through libtiff.
// Pixel size travels in XResolution/YResolution (ResolutionUnit = centimetre, as ImageJ and
// beamline software write it) and frame metadata in ImageDescription as a JSON object.
#include "image/image.hpp"

#include <filesystem>

namespace mush::analysis {

// Reads every page of a TIFF file. Throws InputError naming the file and the page when it cannot
// be read, is not single-channel greyscale of 8/16 bits (or 32-bit float), or when the pages of a
// stack differ in size.
ImageStack read_tiff(const std::filesystem::path& path);
// Reads one page (0-based) of a TIFF file.
Image read_tiff_image(const std::filesystem::path& path, size_t page = 0);

// Writes the stack as a multi-page TIFF with `bits` 8 or 16 (values rounded and clamped to the
// integer range; the count of clamped pixels is returned) or 32 (float). Atomic.
size_t write_tiff(const std::filesystem::path& path, const ImageStack& stack, int bits);
size_t write_tiff(const std::filesystem::path& path, const Image& image, int bits,
                  double pixel_size_m = 0.0);

} // namespace mush::analysis
