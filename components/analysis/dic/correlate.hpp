#pragma once
// Correlation of one image pair on a regular grid of calculation points.
//
// Initial guesses are reliability-guided and neighbour-seeded, in deterministic wavefronts: the
// seed point is found by an integer ZNCC search and refined; then, round after round, every
// unsolved point next to a solved one is refined from the shape function of its best-correlating
// solved neighbour (extrapolated to its position). Points of a round are independent, so a round
// runs in parallel (OpenMP) and the result does not depend on the thread count. A point that
// correlates below min_zncc from its seeded guess gets a fresh integer search before rejection.
#include "dic/dic_field.hpp"
#include "dic/settings.hpp"
#include "image/image.hpp"

#include <string>

namespace mush::analysis {

struct DicStats {
    size_t points = 0, valid = 0, searched = 0; // searched: points that needed an integer search
    double mean_iterations = 0, mean_zncc = 0;
    double wall_s = 0;
};

// Throws InputError when the images differ in size or the subset does not fit.
DicField correlate(const Image& ref, const Image& def, const DicSettings& s,
                   DicStats* stats = nullptr);

// Grid of calculation points for an image of w x h: first point half a subset (+ margin) from the
// edge, then every `step` px while the subset fits.
DicField make_grid(int w, int h, const DicSettings& s);

} // namespace mush::analysis
