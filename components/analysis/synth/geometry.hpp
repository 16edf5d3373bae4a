#pragma once
// Where the detector looks: pixel (i, j) has its centre at x = origin_x + (i + 1/2) p and
// y = origin_y + (height - j - 1/2) p, i.e. physical y points up (the push plate moves up) and
// image rows run down, as on a radiograph.
namespace mush::analysis {

struct ImagingGeometry {
    int width = 1024, height = 1024; // px
    double pixel_size_m = 2.5e-6;    // m (Table 1: 2.5 um)
    double origin_x_m = 0, origin_y_m = 0; // m, lower-left corner of the field of view
    int supersample = 4;             // sub-samples per pixel side on grain edges

    double px_x(double x_m) const { return (x_m - origin_x_m) / pixel_size_m - 0.5; }
    double px_y(double y_m) const { return height - 0.5 - (y_m - origin_y_m) / pixel_size_m; }
    double x_m(double i) const { return origin_x_m + (i + 0.5) * pixel_size_m; }
    double y_m(double j) const { return origin_y_m + (height - j - 0.5) * pixel_size_m; }
};

// Sample drift: the sample (stage, furnace) moves relative to the detector by (dx, dy) m per
// frame, so frame k sees the scene shifted by k (dx, dy): the same as the field of view moving
// the other way.
inline ImagingGeometry drifted(ImagingGeometry g, double dx_m_per_frame, double dy_m_per_frame,
                               int frame) {
    g.origin_x_m -= dx_m_per_frame * frame;
    g.origin_y_m -= dy_m_per_frame * frame;
    return g;
}

} // namespace mush::analysis
