#pragma once
// A single-channel image of float grey values (row-major, y pointing down as in every image file)
// and a stack of such frames with the metadata a beamline or a DIC code needs: pixel size and
// per-frame time/label. Grey values keep the scale they were read with (counts for 8/16-bit files).
#include <cmath>
#include <cstddef>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace mush::analysis {

struct Image {
    int width = 0, height = 0;
    std::vector<float> pixels; // pixels[y * width + x]

    Image() = default;
    Image(int w, int h, float value = 0.0f)
        : width(w), height(h), pixels(static_cast<size_t>(w) * static_cast<size_t>(h), value) {}
    float& at(int x, int y) { return pixels[static_cast<size_t>(y) * width + x]; }
    float at(int x, int y) const { return pixels[static_cast<size_t>(y) * width + x]; }
    float* row(int y) { return pixels.data() + static_cast<size_t>(y) * width; }
    const float* row(int y) const { return pixels.data() + static_cast<size_t>(y) * width; }
    size_t size() const { return pixels.size(); }
    bool empty() const { return pixels.empty(); }
    bool same_shape(const Image& o) const { return width == o.width && height == o.height; }
};

// Metadata of one frame. NaN/empty when the source did not say.
struct FrameInfo {
    double time_s = std::numeric_limits<double>::quiet_NaN();
    std::string label;
};

struct ImageStack {
    std::vector<Image> frames;
    std::vector<FrameInfo> info;  // one per frame
    double pixel_size_m = 0.0;    // 0: unknown
    int bits_per_sample = 16;     // of the source (8, 16 or 32 for float)
    nlohmann::json metadata = nlohmann::json::object(); // beamline-like attributes (SI)

    size_t size() const { return frames.size(); }
    int width() const { return frames.empty() ? 0 : frames[0].width; }
    int height() const { return frames.empty() ? 0 : frames[0].height; }
    void push(Image im, FrameInfo fi = {}) {
        frames.push_back(std::move(im));
        info.push_back(std::move(fi));
    }
};

// Mean and population standard deviation over finite pixels.
struct Moments {
    double mean = 0, stddev = 0;
    size_t count = 0;
};
inline Moments moments(const Image& im) {
    Moments m;
    double s = 0, s2 = 0;
    for (float v : im.pixels)
        if (std::isfinite(v)) {
            s += v;
            s2 += double(v) * v;
            ++m.count;
        }
    if (m.count) {
        m.mean = s / m.count;
        m.stddev = std::sqrt(std::max(0.0, s2 / m.count - m.mean * m.mean));
    }
    return m;
}

} // namespace mush::analysis
