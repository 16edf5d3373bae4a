#include "measure/measurement_circle.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <numbers>

namespace mush::dem {

Measurer::Measurer(const Simulation& sim) : sim_(sim), contacts_(sim.contacts()) {
    const Bodies& B = sim.bodies();
    const Circles& C = sim.circles();
    body_moment_.assign(B.size(), Eigen::Matrix2d::Zero());
    auto add = [&](int32_t circle, const Vec2& point, const Vec2& f) {
        const auto b = size_t(C.body[size_t(circle)]);
        body_moment_[b] += (point - B.position[b]) * f.transpose();
    };
    for (const auto& c : contacts_) {
        add(c.circle_j, c.point, c.force_on_j);
        if (c.circle_i >= 0)
            add(c.circle_i, c.point, -c.force_on_j);
    }
    for (double r : C.radius)
        r_max_ = std::max(r_max_, r);
    if (C.size() == 0)
        return;
    lo_ = C.position[0];
    Vec2 hi = lo_;
    for (const auto& p : C.position) {
        lo_ = lo_.cwiseMin(p);
        hi = hi.cwiseMax(p);
    }
    cell_ = std::max(4 * r_max_, 1e-12);
    nx_ = int((hi.x() - lo_.x()) / cell_) + 1;
    ny_ = int((hi.y() - lo_.y()) / cell_) + 1;
    auto bucket = [&](const std::vector<Vec2>& pts, std::vector<int32_t>& start,
                      std::vector<int32_t>& items) {
        start.assign(size_t(nx_ * ny_) + 1, 0);
        for (const auto& p : pts)
            ++start[size_t(cell_index(p)) + 1];
        for (size_t q = 1; q < start.size(); ++q)
            start[q] += start[q - 1];
        items.resize(pts.size());
        std::vector<int32_t> fill(start.begin(), start.end() - 1);
        for (size_t k = 0; k < pts.size(); ++k)
            items[size_t(fill[size_t(cell_index(pts[k]))]++)] = int32_t(k);
    };
    bucket(C.position, start_, items_);
    std::vector<Vec2> cp;
    for (const auto& c : contacts_)
        cp.push_back(c.point);
    bucket(cp, contact_start_, contact_items_);
}

int Measurer::cell_index(const Vec2& p) const {
    const int ix = std::clamp(int((p.x() - lo_.x()) / cell_), 0, nx_ - 1);
    const int iy = std::clamp(int((p.y() - lo_.y()) / cell_), 0, ny_ - 1);
    return iy * nx_ + ix;
}

template <typename F>
void Measurer::for_circles_near(const Vec2& c, double reach, const std::vector<int32_t>& start,
                                const std::vector<int32_t>& items, F&& f) const {
    const int x0 = std::clamp(int((c.x() - reach - lo_.x()) / cell_), 0, nx_ - 1);
    const int x1 = std::clamp(int((c.x() + reach - lo_.x()) / cell_), 0, nx_ - 1);
    const int y0 = std::clamp(int((c.y() - reach - lo_.y()) / cell_), 0, ny_ - 1);
    const int y1 = std::clamp(int((c.y() + reach - lo_.y()) / cell_), 0, ny_ - 1);
    for (int y = y0; y <= y1; ++y)
        for (int x = x0; x <= x1; ++x) {
            const int q = y * nx_ + x;
            for (int32_t k = start[size_t(q)]; k < start[size_t(q) + 1]; ++k)
                f(items[size_t(k)]);
        }
}

MeasurementResult Measurer::measure(const Vec2& center, double R) const {
    const Bodies& B = sim_.bodies();
    const Circles& C = sim_.circles();
    MeasurementResult m;
    m.center = center;
    m.radius = R;
    const CircleShape mc{center, R};
    double solid = 0;
    std::vector<char> body_seen;
    for_circles_near(center, R + r_max_, start_, items_, [&](int32_t k) {
        const auto c = size_t(k);
        if ((C.position[c] - center).norm() >= R + C.radius[c])
            return;
        solid += lens_moments(mc, {C.position[c], C.radius[c]}).area;
        // The lens between the two circles of one clump: counted by its first circle.
        const auto b = size_t(C.body[c]);
        for (int32_t o = int32_t(c) + 1; o < B.circle_begin[b + 1]; ++o) {
            const AreaMoments l = lens_moments({C.position[c], C.radius[c]},
                                               {C.position[size_t(o)], C.radius[size_t(o)]});
            if (l.area > 0 && (l.centroid - center).norm() < R)
                solid -= l.area;
        }
    });
    // Contact overlaps (circle-circle only; a wall takes no area inside).
    for_circles_near(center, R, contact_start_, contact_items_, [&](int32_t k) {
        const ContactView& cv = contacts_[size_t(k)];
        // A bonded pair that touches is listed twice, as a contact and as its bond: its lens
        // is taken out once, with the contact.
        if (cv.circle_i < 0 || cv.bonded || cv.overlap <= 0 || (cv.point - center).norm() >= R)
            return;
        const auto i = size_t(cv.circle_i), j = size_t(cv.circle_j);
        solid -= lens_moments({C.position[i], C.radius[i]}, {C.position[j], C.radius[j]}).area;
    });
    const double area = std::numbers::pi * R * R;
    m.packing_fraction = solid / area;
    m.void_ratio = (1 - m.packing_fraction) / m.packing_fraction;
    Eigen::Matrix2d s = Eigen::Matrix2d::Zero();
    for (size_t b = 0; b < B.size(); ++b)
        if ((B.position[b] - center).squaredNorm() < R * R) {
            s -= body_moment_[b];
            ++m.bodies_inside;
        }
    s /= area;
    m.stress = 0.5 * (s + s.transpose());
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(m.stress);
    const double s1 = eig.eigenvalues()(1), s2 = eig.eigenvalues()(0);
    m.p_mean = 0.5 * (s1 + s2);
    m.q_half = 0.5 * (s1 - s2);
    m.q_full = s1 - s2;
    return m;
}

} // namespace mush::dem
