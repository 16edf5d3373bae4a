#pragma once
// Detector effects applied to a noise-free intensity (counts), each optional: scintillator/optics
// blur (Gaussian), a smooth multiplicative flat-field pattern (beam profile and scintillator
// non-uniformity), dose drift from frame to frame (storage-ring decay, monochromator), photon
// (Poisson) noise, dark current and Gaussian read noise. Deterministic for seed and frame.
#include "image/image.hpp"

#include <cstdint>

namespace mush::analysis {

struct DetectorModel {
    double blur_sigma_px = 0;       // px
    bool poisson = false;           // photon noise on the detected counts
    double read_noise_counts = 0;   // counts RMS
    double dark_counts = 0;         // counts, mean dark current offset per exposure
    double flat_amplitude = 0;      // relative amplitude of the flat-field pattern
    double flat_period_px = 700;    // px, length scale of the pattern
    double dose_drift_per_frame = 0; // relative dose change per frame (-0.001: 0.1% decay)
    uint64_t seed = 1;
};

// The multiplicative flat-field pattern (mean ~1).
Image flat_field_pattern(int w, int h, const DetectorModel& d);
// Dose factor of frame k: (1 + drift)^k.
double dose_factor(const DetectorModel& d, int frame);
// Raw detector image of `ideal` (counts) for frame k. `stream` separates noise realisations of
// different image kinds (sample, open beam, dark) of the same frame.
Image expose(const Image& ideal, const DetectorModel& d, int frame, uint64_t stream = 0);
// Dark image (no beam) and open-beam image (beam, no sample, intensity `open_counts`).
Image dark_image(int w, int h, const DetectorModel& d, int frame);
// `realisation` picks an independent draw of the noise at the same frame (dose): averaging
// open beams of one frame takes distinct realisations, not one image several times.
Image open_beam_image(int w, int h, double open_counts, const DetectorModel& d, int frame,
                      int realisation = 0);

} // namespace mush::analysis
