#include "synth/detector.hpp"

#include "image/filters.hpp"

#include <cmath>
#include <random>

namespace mush::analysis {
namespace {

std::mt19937_64 rng_for(const DetectorModel& d, int frame, uint64_t stream, int row) {
    // std::seed_seq keeps 32 bits of each value: a seed's high word goes in as a value of its
    // own (seeds below 2^32 keep the streams they always had).
    const auto lo = static_cast<uint32_t>(d.seed), hi = static_cast<uint32_t>(d.seed >> 32);
    const auto f = static_cast<uint32_t>(frame), st = static_cast<uint32_t>(stream),
               rw = static_cast<uint32_t>(row);
    if (hi == 0 && (stream >> 32) == 0) {
        std::seed_seq seq{lo, f, st, rw};
        return std::mt19937_64(seq);
    }
    std::seed_seq seq{lo, f, st, rw, hi, static_cast<uint32_t>(stream >> 32)};
    return std::mt19937_64(seq);
}

void add_noise(Image& im, const DetectorModel& d, int frame, uint64_t stream) {
#pragma omp parallel for schedule(static)
    for (int j = 0; j < im.height; ++j) {
        auto rng = rng_for(d, frame, stream, j); // one stream per row: thread-count independent
        std::normal_distribution<double> read(0.0, 1.0);
        float* r = im.row(j);
        for (int i = 0; i < im.width; ++i) {
            double v = std::max(0.0, double(r[i]));
            if (d.poisson) {
                if (v <= 0) {
                    // No counts. poisson_distribution needs a mean > 0; the draw it made here
                    // (libstdc++'s: one number from the engine) is still taken, so that the
                    // pixels after it keep their noise.
                    rng.discard(1);
                    v = 0;
                } else if (v < 1000) {
                    std::poisson_distribution<long> p(v);
                    v = double(p(rng));
                } else { // Gaussian limit of the Poisson law, much faster
                    v += std::sqrt(v) * read(rng);
                }
            }
            v += d.dark_counts;
            if (d.read_noise_counts > 0)
                v += d.read_noise_counts * read(rng);
            r[i] = static_cast<float>(v);
        }
    }
}

} // namespace

Image flat_field_pattern(int w, int h, const DetectorModel& d) {
    Image f(w, h, 1.0f);
    if (d.flat_amplitude == 0)
        return f;
    std::mt19937_64 rng(d.seed * 7919 + 13);
    std::uniform_real_distribution<double> ph(0, 2 * M_PI);
    const double a = ph(rng), b = ph(rng), c = ph(rng);
    const double k = 2 * M_PI / d.flat_period_px;
    for (int j = 0; j < h; ++j)
        for (int i = 0; i < w; ++i) {
            // A vertical beam profile plus a tilted ripple: smooth, like a bending-magnet beam.
            const double v = 0.6 * std::cos(k * j + a) + 0.3 * std::sin(k * 0.7 * i + b) +
                             0.1 * std::cos(k * 1.3 * (i + j) + c);
            f.at(i, j) = static_cast<float>(1 + d.flat_amplitude * v);
        }
    return f;
}

double dose_factor(const DetectorModel& d, int frame) {
    return std::pow(1 + d.dose_drift_per_frame, frame);
}

Image expose(const Image& ideal, const DetectorModel& d, int frame, uint64_t stream) {
    Image im = d.blur_sigma_px > 0 ? gaussian_blur(ideal, d.blur_sigma_px) : ideal;
    const Image flat = flat_field_pattern(im.width, im.height, d);
    const double dose = dose_factor(d, frame);
    for (size_t k = 0; k < im.size(); ++k)
        im.pixels[k] = static_cast<float>(im.pixels[k] * flat.pixels[k] * dose);
    add_noise(im, d, frame, stream + 1);
    return im;
}

Image dark_image(int w, int h, const DetectorModel& d, int frame) {
    Image im(w, h, 0.0f);
    DetectorModel nd = d;
    nd.poisson = false;
    add_noise(im, nd, frame, 1000003);
    return im;
}

Image open_beam_image(int w, int h, double open_counts, const DetectorModel& d, int frame,
                      int realisation) {
    return expose(Image(w, h, static_cast<float>(open_counts)), d, frame,
                  2000003 + 7919 * uint64_t(realisation));
}

} // namespace mush::analysis
