#include "dic/bspline_image.hpp"
#include "dic/correlate.hpp"
#include "dic/sequence.hpp"
#include "dic/strain.hpp"
#include "image/filters.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <random>

using namespace mush::analysis;

namespace {
// Smooth random speckle as a sum of Gaussian blobs, evaluated analytically at any point, so a
// deformed image is the exact pattern at the mapped position (no interpolation in the truth).
struct Speckle {
    std::vector<double> x, y, a;
    double r = 2.5;
    explicit Speckle(int w, int h, unsigned seed) {
        std::mt19937 rng(seed);
        std::uniform_real_distribution<double> ux(-10, w + 10), uy(-10, h + 10), ua(0.5, 1.0);
        const int n = static_cast<int>(0.05 * (w + 20) * (h + 20));
        for (int i = 0; i < n; ++i) {
            x.push_back(ux(rng));
            y.push_back(uy(rng));
            a.push_back(ua(rng));
        }
    }
    double operator()(double px, double py) const {
        double s = 20;
        for (size_t i = 0; i < x.size(); ++i) {
            const double dx = px - x[i], dy = py - y[i];
            const double d2 = dx * dx + dy * dy;
            if (d2 < 36 * r * r)
                s += 180 * a[i] * std::exp(-d2 / (2 * r * r));
        }
        return s;
    }
    // Image of the pattern displaced by u(X): I(x) = P(X) with x = X + u(X), inverted by fixed
    // point iteration for the smooth fields used here.
    template <typename F>
    Image render(int w, int h, F disp) const {
        Image im(w, h);
        for (int j = 0; j < h; ++j)
            for (int i = 0; i < w; ++i) {
                double X = i, Y = j;
                for (int it = 0; it < 20; ++it) {
                    double ux, uy;
                    disp(X, Y, ux, uy);
                    X = i - ux;
                    Y = j - uy;
                }
                im.at(i, j) = static_cast<float>((*this)(X, Y));
            }
        return im;
    }
};
} // namespace

TEST_CASE("the B-spline interpolant reproduces pixels and smooth functions") {
    Image im(40, 30);
    for (int y = 0; y < 30; ++y)
        for (int x = 0; x < 40; ++x)
            im.at(x, y) = static_cast<float>(100 + 20 * std::sin(0.3 * x) * std::cos(0.2 * y));
    BSplineImage s(im);
    CHECK(s.value(7.0, 9.0) == Approx(im.at(7, 9)).margin(1e-3));
    const double x = 17.37, y = 12.81;
    CHECK(s.value(x, y) == Approx(100 + 20 * std::sin(0.3 * x) * std::cos(0.2 * y)).margin(0.02));
    float v, gx, gy;
    s.value_gradient(static_cast<float>(x), static_cast<float>(y), v, gx, gy);
    CHECK(gx == Approx(6 * std::cos(0.3 * x) * std::cos(0.2 * y)).margin(0.01));
    CHECK(gy == Approx(-4 * std::sin(0.3 * x) * std::sin(0.2 * y)).margin(0.01));
}

TEST_CASE("polar decomposition removes a rigid rotation from the strain") {
    const double th = 0.3;
    Eigen::Matrix2d R;
    R << std::cos(th), -std::sin(th), std::sin(th), std::cos(th);
    Eigen::Matrix2d U;
    U << 1.02, 0.005, 0.005, 0.99;
    const Eigen::Matrix2d back = right_stretch(R * U);
    CHECK((back - U).norm() < 1e-12);
}

TEST_CASE("IC-GN recovers a sub-pixel shift plus a uniform stretch of a speckle image") {
    const int w = 160, h = 120;
    Speckle sp(w, h, 7);
    const Image ref = sp.render(w, h, [](double, double, double& ux, double& uy) {
        ux = 0;
        uy = 0;
    });
    // u = 2.3 + 0.004 (X - 80), v = -1.7 - 0.003 (Y - 60): large enough to need the search.
    const Image def = sp.render(w, h, [](double X, double Y, double& ux, double& uy) {
        ux = 2.3 + 0.004 * (X - 80);
        uy = -1.7 - 0.003 * (Y - 60);
    });
    DicSettings s;
    s.subset = 31;
    s.step = 10;
    DicStats st;
    const DicField f = correlate(ref, def, s, &st);
    double worst = 0, worst_e = 0;
    for (int j = 0; j < f.ny; ++j)
        for (int i = 0; i < f.nx; ++i) {
            const size_t k = f.index(i, j);
            // Points whose deformed subset leaves the image are rejected, all others must be valid.
            const bool fits = f.x(i) > 15 + 4 && f.x(i) < w - 16 - 4 && f.y(j) > 15 + 3 &&
                              f.y(j) < h - 16 - 3;
            if (!fits)
                continue;
            REQUIRE(f.valid(k));
            worst = std::max(worst, std::fabs(f.u[k] - (2.3 + 0.004 * (f.x(i) - 80))));
            worst = std::max(worst, std::fabs(f.v[k] - (-1.7 - 0.003 * (f.y(j) - 60))));
            worst_e = std::max(worst_e, std::fabs(f.exx[k] - 0.004));
            worst_e = std::max(worst_e, std::fabs(f.eyy[k] + 0.003));
        }
    CHECK(worst < 0.01);
    CHECK(worst_e < 2e-4);
}

TEST_CASE("a stack's increments are summed along the material point") {
    const int w = 140, h = 100;
    Speckle sp(w, h, 11);
    ImageStack st;
    for (int k = 0; k < 3; ++k)
        st.push(sp.render(w, h, [k](double X, double, double& ux, double& uy) {
            ux = 1.5 * k + 0.01 * k * (X - 70);
            uy = 0.4 * k;
        }));
    DicSettings s;
    s.subset = 25;
    s.step = 12;
    const auto fields = accumulate_sequence(st, s);
    REQUIRE(fields.size() == 2);
    const DicField& f = fields[1];
    double worst = 0;
    for (int j = 0; j < f.ny; ++j)
        for (int i = 0; i < f.nx; ++i) {
            const size_t k = f.index(i, j);
            if (!f.valid(k))
                continue;
            worst = std::max(worst, std::fabs(f.u[k] - (3.0 + 0.02 * (f.x(i) - 70))));
            worst = std::max(worst, std::fabs(f.v[k] - 0.8));
        }
    CHECK(f.valid_count() > f.size() * 7 / 10);
    CHECK(worst < 0.02);
}

TEST_CASE("paper sizes from the grain size match Table 2") {
    CHECK(paper_subset_px(52) == 165);
    CHECK(paper_step_px(52) == 41);
    CHECK(paper_subset_px(32) == 101);
    CHECK(paper_step_px(48) == 38);
    CHECK(paper_subset_px(44) == 139);
    CHECK(paper_step_px(44) == 35);
    CHECK(paper_ball_radius_px(52) == 82);
}

#include <filesystem>
#include <fstream>
#include <unistd.h>

TEST_CASE("DIC CSV round-trips through read_dic_csv") {
    DicField f;
    f.x0 = 18;
    f.y0 = 20;
    f.step = 25;
    f.step_y = 10;
    f.resize(4, 3);
    for (size_t k = 0; k < f.size(); ++k) {
        f.u[k] = 0.1 * k;
        f.v[k] = k == 5 ? NAN : -0.2 * k;
        f.exx[k] = f.eyy[k] = f.exy[k] = 1e-4 * k;
        f.quality[k] = 0.99;
    }
    const auto p = std::filesystem::temp_directory_path() /
                   ("mush-dic-" + std::to_string(getpid()) + ".csv");
    write_dic_csv(p, f);
    const DicField b = read_dic_csv(p);
    CHECK(b.nx == 4);
    CHECK(b.ny == 3);
    CHECK(b.step_y == 10);
    CHECK(b.y(2) == 40);
    CHECK(b.u[7] == Approx(0.7));
    CHECK(std::isnan(b.v[5]));
    std::filesystem::remove(p);
}

TEST_CASE("read_dic_csv keeps the grid of an export with points and columns left out, and "
          "refuses a cell that is not a number") {
    const auto p = std::filesystem::temp_directory_path() /
                   ("mush-dic-gap-" + std::to_string(getpid()) + ".csv");
    auto write = [&](const std::string& body) {
        std::ofstream o(p);
        o << "x,y,u,v,exx,eyy,exy,quality\n" << body;
    };
    // x = 10, 20, 40 (the column at 30 left out), y = 10, 20: pitch 10, 4 columns. The point
    // at x = 40 used to land in a fourth column of a 3-column grid: (40, 10) over (10, 20) and
    // (40, 20) past the end of the arrays.
    write("10,10,1,0,0,0,0,0.9\n20,10,2,0,0,0,0,0.9\n40,10,4,0,0,0,0,0.9\n"
          "10,20,5,0,0,0,0,0.9\n20,20,6,0,0,0,0,0.9\n40,20,8,0,0,0,0,0.9\n");
    const DicField f = read_dic_csv(p);
    CHECK(f.nx == 4);
    CHECK(f.ny == 2);
    CHECK(f.step == 10);
    CHECK(f.u[f.index(3, 0)] == 4);
    CHECK(f.u[f.index(0, 1)] == 5);
    CHECK(f.u[f.index(3, 1)] == 8);
    CHECK_FALSE(f.valid(f.index(2, 0))); // the column left out
    CHECK(f.valid_count() == 6);
    write("10,10,1,,0,0,0,0.9\n");
    CHECK_THROWS_WITH(read_dic_csv(p),
                      Catch::Contains("line 2, column 4") && Catch::Contains("is not a number"));
    write("10,10,1,0,0,0,0,0.9\n10,10,2,0,0,0,0,0.9\n");
    CHECK_THROWS_WITH(read_dic_csv(p), Catch::Contains("appears twice"));
    write("10.5,10,1,0,0,0,0,0.9\n");
    CHECK_THROWS_WITH(read_dic_csv(p), Catch::Contains("whole pixels"));
    std::filesystem::remove(p);
}
