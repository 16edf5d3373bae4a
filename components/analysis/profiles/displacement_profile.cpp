#include "profiles/displacement_profile.hpp"

#include "common/error.hpp"
#include "dic/sequence.hpp"

#include <cmath>

namespace mush::analysis {

std::vector<double> DisplacementProfile::relative() const {
    std::vector<double> r(delta_m.size());
    for (size_t i = 0; i < r.size(); ++i)
        r[i] = delta_m[i] / plate_displacement_m;
    return r;
}

DisplacementProfile displacement_profile(const DicField& f, const ProfileLine& l, double uy) {
    if (!(uy > 0))
        throw InputError("displacement profile: the push-plate displacement must be > 0 m, got " +
                         std::to_string(uy));
    if (!(l.dy_m > 0) || !(l.y2_m > l.y1_m))
        throw InputError("displacement profile: need 0 < dY and Y1 < Y2");
    std::vector<double> mag(f.size());
    for (size_t k = 0; k < f.size(); ++k)
        mag[k] = std::hypot(f.u[k], f.v[k]) * l.pixel_size_m;
    DisplacementProfile p;
    p.plate_displacement_m = uy;
    const long n = std::lround((l.y2_m - l.y1_m) / l.dy_m);
    for (long i = 0; i <= n; ++i) {
        const double Y = l.y1_m + i * l.dy_m;
        const double row = l.y_plate_px + l.direction * Y / l.pixel_size_m;
        p.Y_m.push_back(Y);
        p.delta_m.push_back(sample_grid(f, mag, l.x_px, row));
    }
    return p;
}

double e_norm(const DisplacementProfile& a, const DisplacementProfile& b) {
    if (a.Y_m.size() != b.Y_m.size())
        throw InputError("e_norm: profiles have different scan points (" +
                         std::to_string(a.Y_m.size()) + " vs " + std::to_string(b.Y_m.size()) +
                         ")");
    const auto ra = a.relative(), rb = b.relative();
    double s = 0;
    size_t n = 0;
    for (size_t i = 0; i < ra.size(); ++i)
        if (std::isfinite(ra[i]) && std::isfinite(rb[i])) {
            s += std::fabs(ra[i] - rb[i]);
            ++n;
        }
    // With uniform scan steps, (1/(Y2-Y1)) sum |.| dY is the mean over the scan points.
    return n ? 100.0 * s / n : NAN;
}

} // namespace mush::analysis
