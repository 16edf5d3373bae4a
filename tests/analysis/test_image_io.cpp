#include "common/error.hpp"
#include "image/hdf5_stack.hpp"
#include "tiff/tiff_io.hpp"

#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <tiffio.h>
#include <unistd.h>

namespace fs = std::filesystem;
using namespace mush::analysis;

namespace {
fs::path tmp(const std::string& name) {
    fs::path d = fs::temp_directory_path() / ("mush-img-" + std::to_string(getpid()));
    fs::create_directories(d);
    return d / name;
}
ImageStack ramp_stack(int frames, float scale) {
    ImageStack st;
    st.pixel_size_m = 2.5e-6;
    st.metadata = {{"energy_J", 16e3 * 1.602176634e-19}, {"facility", "test"}};
    for (int k = 0; k < frames; ++k) {
        Image im(37, 23);
        for (int y = 0; y < im.height; ++y)
            for (int x = 0; x < im.width; ++x)
                im.at(x, y) = std::fmod(scale * (x + 3 * y + 7 * k), scale * 100);
        st.push(im, FrameInfo{1.0 * k, "frame" + std::to_string(k)});
    }
    return st;
}
} // namespace

TEST_CASE("16-bit TIFF stacks round-trip pixels, pixel size and frame metadata") {
    auto st = ramp_stack(3, 600.f);
    auto p = tmp("s16.tif");
    REQUIRE(write_tiff(p, st, 16) == 0);
    auto back = read_tiff(p);
    REQUIRE(back.size() == 3);
    REQUIRE(back.width() == 37);
    REQUIRE(back.height() == 23);
    CHECK(back.bits_per_sample == 16);
    CHECK(back.pixel_size_m == Approx(2.5e-6).epsilon(1e-6));
    CHECK(back.info[2].time_s == 2.0);
    CHECK(back.info[1].label == "frame1");
    CHECK(back.metadata["facility"] == "test");
    for (size_t k = 0; k < 3; ++k)
        CHECK(back.frames[k].pixels == st.frames[k].pixels);
}

TEST_CASE("8-bit TIFF writing rounds and counts clamped pixels") {
    Image im(4, 1);
    im.pixels = {-3.f, 10.4f, 254.6f, 300.f};
    auto p = tmp("s8.tif");
    CHECK(write_tiff(p, im, 8) == 2);
    auto back = read_tiff_image(p);
    CHECK(back.pixels == std::vector<float>{0.f, 10.f, 255.f, 255.f});
}

TEST_CASE("DIC Challenge sample 5 reference reads as 512x512 8-bit") {
    auto st = read_tiff(fs::path(MUSH_TEST_DATA_DIR) / "dic-challenge/sample5/Sample5 Reference.tif");
    REQUIRE(st.size() == 1);
    CHECK(st.width() == 512);
    CHECK(st.height() == 512);
    CHECK(st.bits_per_sample == 8);
    auto m = moments(st.frames[0]);
    CHECK(m.mean > 10);
    CHECK(m.mean < 250);
}

TEST_CASE("unreadable and inconsistent stacks are refused with the file named") {
    auto bad = tmp("garbage.tif");
    std::ofstream(bad) << "this is not a tiff";
    CHECK_THROWS_WITH(read_tiff(bad), Catch::Contains("garbage.tif"));
    CHECK_THROWS_AS(read_tiff(tmp("missing.tif")), mush::InputError);

    // Two pages of different size, written with libtiff directly.
    auto p = tmp("mixed.tif");
    TIFF* t = TIFFOpen(p.c_str(), "w");
    for (int k = 0; k < 2; ++k) {
        const uint32_t w = 8 + 4 * k, h = 6;
        TIFFSetField(t, TIFFTAG_IMAGEWIDTH, w);
        TIFFSetField(t, TIFFTAG_IMAGELENGTH, h);
        TIFFSetField(t, TIFFTAG_BITSPERSAMPLE, 8);
        TIFFSetField(t, TIFFTAG_SAMPLESPERPIXEL, 1);
        TIFFSetField(t, TIFFTAG_PHOTOMETRIC, PHOTOMETRIC_MINISBLACK);
        TIFFSetField(t, TIFFTAG_PLANARCONFIG, PLANARCONFIG_CONTIG);
        std::vector<unsigned char> row(w, 7);
        for (uint32_t y = 0; y < h; ++y)
            TIFFWriteScanline(t, row.data(), y, 0);
        TIFFWriteDirectory(t);
    }
    TIFFClose(t);
    CHECK_THROWS_WITH(read_tiff(p), Catch::Contains("inconsistent stack") &&
                                        Catch::Contains("page 1 is 12x6"));
}

TEST_CASE("HDF5 stacks round-trip and read plain 3D datasets") {
    auto st = ramp_stack(2, 300.f);
    auto p = tmp("s.h5");
    write_h5_stack(p, st, 16);
    CHECK(fs::exists(tmp("s.xmf")));
    auto back = read_stack(p.string());
    REQUIRE(back.size() == 2);
    CHECK(back.pixel_size_m == 2.5e-6);
    CHECK(back.info[1].time_s == 1.0);
    CHECK(back.frames[1].pixels == st.frames[1].pixels);
    CHECK(back.metadata["facility"] == "test");
    CHECK_THROWS_WITH(read_stack(p.string() + ":/images/time"), Catch::Contains("rank 1"));
    CHECK_THROWS_WITH(read_stack("x.png"), Catch::Contains("unknown extension"));
}
