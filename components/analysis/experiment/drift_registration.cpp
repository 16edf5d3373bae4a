#include "experiment/drift_registration.hpp"

#include "common/error.hpp"
#include "dic/bspline_image.hpp"

#include <algorithm>
#include <cmath>
#include <string>

namespace mush::analysis {

namespace {

// Centroid of the absorption 1 - T / background over the window [i0, i1] x [j0, j1]
// (inclusive); the background is the median of the window's border, its noise the border's MAD.
// Each pixel weighs by how much it absorbs above a threshold of 5 noise sigmas (at least 0.05),
// so the weight grows smoothly from zero at the marker's blurred edge and the background's
// noise adds nothing. Returns false unless at least a quarter of a marker of radius `r_px`
// absorbs and the centroid lies within `r_px` of the guess the window is centred on (else it is
// not the marker, or the marker moved more than its radius since the last frame).
bool centroid(const Image& im, int i0, int i1, int j0, int j1, double r_px, double guess_x,
              double guess_y, double& x, double& y) {
    std::vector<float> border;
    for (int i = i0; i <= i1; ++i) {
        border.push_back(im.at(i, j0));
        border.push_back(im.at(i, j1));
    }
    for (int j = j0 + 1; j < j1; ++j) {
        border.push_back(im.at(i0, j));
        border.push_back(im.at(i1, j));
    }
    border.erase(
        std::remove_if(border.begin(), border.end(), [](float v) { return !std::isfinite(v); }),
        border.end());
    if (border.size() < 8)
        return false;
    auto median = [](std::vector<float>& v) {
        std::nth_element(v.begin(), v.begin() + long(v.size() / 2), v.end());
        return double(v[v.size() / 2]);
    };
    const double bg = median(border);
    if (!(bg > 0))
        return false;
    for (float& v : border)
        v = std::fabs(v - float(bg));
    const double threshold = std::max(0.05, 5 * 1.4826 * median(border) / bg);
    double sw = 0, sx = 0, sy = 0;
    int absorbing = 0;
    for (int j = j0; j <= j1; ++j)
        for (int i = i0; i <= i1; ++i) {
            const double w = 1.0 - im.at(i, j) / bg - threshold;
            if (w > 0) {
                sw += w;
                sx += w * i;
                sy += w * j;
                ++absorbing;
            }
        }
    if (!(sw > 0) || absorbing < 0.25 * M_PI * r_px * r_px)
        return false;
    x = sx / sw;
    y = sy / sw;
    return std::hypot(x - guess_x, y - guess_y) <= r_px;
}

} // namespace

MarkerDrift track_markers(const ImageStack& frames, const std::vector<double>& x_px,
                          const std::vector<double>& y_px, double radius_px, int clean_rows) {
    if (x_px.size() != y_px.size() || x_px.empty() || !(radius_px > 0))
        throw InputError("fiducials: " + std::to_string(x_px.size()) + " x and " +
                         std::to_string(y_px.size()) + " y positions, radius " +
                         std::to_string(radius_px) +
                         " px: expected at least one marker, as many of each, a radius > 0");
    // The window holds the marker, its blur and a border of background (3 px) after a move of
    // up to 2 px since the last frame; the centroid accepts a move of up to the radius.
    const int half = int(std::ceil(radius_px)) + 5;
    // The marker's absorption reaches its radius plus the blur (2 sigma of 1 px).
    const double marker_reach = radius_px + 2;
    const size_t m = x_px.size();
    std::vector<double> x0(m), y0(m), x(m), y(m);
    MarkerDrift out;
    for (size_t k = 0; k < frames.size(); ++k) {
        const Image& im = frames.frames[k];
        // The blur of the sample's edge reaches 2-3 px into the clean rows: the windows stop
        // 3 px short of it.
        const int rows = clean_rows > 0 ? std::min(clean_rows - 3, im.height) : im.height;
        double mx = 0, my = 0;
        std::vector<double> sx(m), sy(m);
        for (size_t i = 0; i < m; ++i) {
            double cx = k == 0 ? x_px[i] : x[i], cy = k == 0 ? y_px[i] : y[i];
            // The clean rows are the cell's: a marker that has risen by s px has the sample's
            // edge s px higher too.
            const int rows_i =
                rows +
                (k == 0 || clean_rows <= 0 ? 0 : int(std::floor(std::min(0.0, y[i] - y0[i]))));
            // Twice: the second window is centred on the first estimate. The window is cut to
            // the clean rows; the marker itself, with its blur, must stay inside them.
            for (int pass = 0; pass < 2; ++pass) {
                const int ic = int(std::lround(cx)), jc = int(std::lround(cy));
                const int i0 = ic - half, i1 = ic + half;
                const int j0 = std::max(0, jc - half), j1 = std::min(rows_i - 1, jc + half);
                if (i0 < 0 || i1 >= im.width || cy - marker_reach < j0 || cy + marker_reach > j1)
                    throw InputError(
                        "fiducials: marker " + std::to_string(i + 1) + " (declared at " +
                        std::to_string(x_px[i]) + ", " + std::to_string(y_px[i]) + " px) is at (" +
                        std::to_string(cx) + ", " + std::to_string(cy) + ") px in frame " +
                        std::to_string(k) + ": the drift takes it within " +
                        std::to_string(marker_reach) + " px of the last row it may use (" +
                        std::to_string(rows_i - 1) +
                        ", 3 short of what lies below) or of the image; declare markers further "
                        "inside, or more window-only rows");
                if (!centroid(im, i0, i1, j0, j1, radius_px, cx, cy, cx, cy))
                    throw InputError(
                        "fiducials: marker " + std::to_string(i + 1) + " (declared at " +
                        std::to_string(x_px[i]) + ", " + std::to_string(y_px[i]) +
                        " px) is not found in frame " + std::to_string(k) +
                        (k == 0 ? ": declared position or radius wrong?"
                                : ": it moved more than its radius since the last frame, or "
                                  "something else absorbs beside it"));
            }
            x[i] = cx;
            y[i] = cy;
            if (k == 0) {
                x0[i] = cx;
                y0[i] = cy;
            }
            sx[i] = cx - x0[i];
            sy[i] = cy - y0[i];
            mx += sx[i] / double(m);
            my += sy[i] / double(m);
        }
        double spread = 0;
        for (size_t i = 0; i < m; ++i)
            spread = std::max(spread, std::hypot(sx[i] - mx, sy[i] - my));
        out.dx_px.push_back(mx);
        out.dy_px.push_back(my);
        out.spread_px.push_back(spread);
    }
    return out;
}

Image shifted_back(const Image& im, double dx, double dy) {
    const BSplineImage spline(im);
    Image out(im.width, im.height);
    const double xmax = im.width - 1, ymax = im.height - 1;
#pragma omp parallel for schedule(static)
    for (int j = 0; j < im.height; ++j)
        for (int i = 0; i < im.width; ++i)
            out.at(i, j) =
                spline.value(std::clamp(i + dx, 0.0, xmax), std::clamp(j + dy, 0.0, ymax));
    return out;
}

} // namespace mush::analysis
