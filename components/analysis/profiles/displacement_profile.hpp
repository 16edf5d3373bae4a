#pragma once
// The 1D relative displacement profile of Fig. 6 and the normalised error of Eq. 11:
// delta(Y) is the displacement magnitude interpolated (bilinearly, from the DIC grid) at distance
// Y ahead of the middle of the push plate along its middle line, scanned every 1 um from
// Y1 = 250 um to Y2 = 3000 um; it is divided by the push-plate displacement u_y.
//   e_norm = 1/(Y2 - Y1) sum_Y |delta_EXP(Y)/u_y^EXP - delta_DEM(Y)/u_y^DEM| dY  x 100%
#include "dic/dic_field.hpp"

#include <vector>

namespace mush::analysis {

struct ProfileLine {
    double x_px = 0;          // the plate's middle line (image column)
    double y_plate_px = 0;    // image row of the plate's top face
    int direction = -1;       // -1: into the sample is up the image (rows decreasing)
    double pixel_size_m = 2.5e-6;
    double y1_m = 250e-6, y2_m = 3000e-6, dy_m = 1e-6;
};

struct DisplacementProfile {
    std::vector<double> Y_m;      // distance ahead of the plate
    std::vector<double> delta_m;  // displacement magnitude (NaN outside the DIC grid)
    double plate_displacement_m = 0;
    std::vector<double> relative() const; // delta / u_y
};

DisplacementProfile displacement_profile(const DicField& f, const ProfileLine& line,
                                         double plate_displacement_m);

// Eq. 11 in percent over the scan points where both profiles are defined. NaN if none.
double e_norm(const DisplacementProfile& experiment, const DisplacementProfile& simulation);

} // namespace mush::analysis
