#include "dic/subset_correlator.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

namespace mush::analysis {

SubsetCorrelator::SubsetCorrelator(const Image& ref, const BSplineImage& ref_spline,
                                   const Image& def, const BSplineImage& def_spline,
                                   const DicSettings& s)
    : ref_(ref), refs_(ref_spline), def_(def), defs_(def_spline), s_(s), half_(s.subset / 2) {
    const size_t n = static_cast<size_t>(s.subset) * s.subset;
    f_.resize(n);
    J_.resize(6 * n);
    g_.resize(n);
}

bool SubsetCorrelator::prepare_reference(int x0, int y0) {
    if (x0 == px0_ && y0 == py0_)
        return ref_ok_;
    px0_ = x0;
    py0_ = y0;
    ref_ok_ = false;
    const int M = half_;
    if (x0 - M < 0 || y0 - M < 0 || x0 + M >= ref_.width || y0 + M >= ref_.height)
        return false;
    double mean = 0;
    size_t i = 0;
    for (int dy = -M; dy <= M; ++dy)
        for (int dx = -M; dx <= M; ++dx, ++i) {
            f_[i] = ref_.at(x0 + dx, y0 + dy);
            mean += f_[i];
        }
    mean /= static_cast<double>(f_.size());
    double ss = 0;
    Eigen::Matrix<double, 6, 6> H = Eigen::Matrix<double, 6, 6>::Zero();
    i = 0;
    for (int dy = -M; dy <= M; ++dy)
        for (int dx = -M; dx <= M; ++dx, ++i) {
            f_[i] = static_cast<float>(f_[i] - mean);
            ss += double(f_[i]) * f_[i];
            float v, gx, gy;
            refs_.value_gradient(static_cast<float>(x0 + dx), static_cast<float>(y0 + dy), v, gx,
                                 gy);
            float* J = &J_[6 * i];
            J[0] = gx;
            J[1] = gx * dx;
            J[2] = gx * dy;
            J[3] = gy;
            J[4] = gy * dx;
            J[5] = gy * dy;
            Eigen::Map<const Eigen::Matrix<float, 6, 1>> j(J);
            H.noalias() += (j.cast<double>() * j.cast<double>().transpose());
        }
    fnorm_ = std::sqrt(ss);
    if (fnorm_ < 1e-6 * f_.size())
        return false; // no grey-level texture: nothing to correlate
    Eigen::FullPivLU<Eigen::Matrix<double, 6, 6>> lu(H);
    if (!lu.isInvertible())
        return false;
    Eigen::Map<Eigen::Matrix<double, 6, 6>> hinv(Hinv_);
    hinv = lu.inverse();
    ref_ok_ = true;
    return true;
}

SubsetResult SubsetCorrelator::refine(int x0, int y0, const Warp& guess) {
    SubsetResult r;
    r.warp = guess;
    if (!prepare_reference(x0, y0))
        return r;
    const int M = half_, N = s_.subset;
    const size_t n = f_.size();
    Warp p = guess;
    double zncc = -1;
    for (int it = 0; it < s_.max_iterations; ++it) {
        r.iterations = it + 1;
        // The warp is affine: checking the four corners keeps every sample inside the image.
        for (int cy = -M; cy <= M; cy += 2 * M)
            for (int cx = -M; cx <= M; cx += 2 * M) {
                const double xw = x0 + cx + p.u + p.ux * cx + p.uy * cy;
                const double yw = y0 + cy + p.v + p.vx * cx + p.vy * cy;
                if (!std::isfinite(xw) || !std::isfinite(yw) || !defs_.inside(xw, yw)) {
                    r.warp = p;
                    return r;
                }
            }
        double gsum = 0;
        size_t i = 0;
        for (int dy = -M; dy <= M; ++dy) {
            // Along a subset row the warped position advances by a constant vector. Positions
            // stay in double: a float has only 2e-4 px resolution at x = 2000 px.
            const double xw = x0 + (-M) * (1 + p.ux) + p.uy * dy + p.u;
            const double yw = y0 + dy + p.v + p.vx * -M + p.vy * dy;
            const double ax = 1 + p.ux, ay = p.vx;
            float* g = &g_[i];
            float rowsum = 0;
            for (int k = 0; k < N; ++k) {
                g[k] = defs_.value(xw + ax * k, yw + ay * k);
                rowsum += g[k];
            }
            gsum += rowsum;
            i += N;
        }
        const double gmean = gsum / static_cast<double>(n);
        double gss = 0;
        for (size_t k = 0; k < n; ++k) {
            g_[k] = static_cast<float>(g_[k] - gmean);
            gss += double(g_[k]) * g_[k];
        }
        const double gnorm = std::sqrt(gss);
        if (gnorm < 1e-6 * n) {
            r.warp = p;
            return r;
        }
        const float scale = static_cast<float>(fnorm_ / gnorm);
        double b[6] = {0, 0, 0, 0, 0, 0};
        double znssd = 0;
        for (size_t k = 0; k < n; ++k) {
            const float res = f_[k] - scale * g_[k];
            znssd += double(res) * res;
            const float* J = &J_[6 * k];
            for (int q = 0; q < 6; ++q)
                b[q] += J[q] * res;
        }
        zncc = 1.0 - 0.5 * znssd / (fnorm_ * fnorm_);
        double d[6];
        for (int q = 0; q < 6; ++q) {
            d[q] = 0;
            for (int m = 0; m < 6; ++m)
                d[q] -= Hinv_[q + 6 * m] * b[m];
        }
        Warp dp{d[0], d[1], d[2], d[3], d[4], d[5]};
        p = p.compose_inverse(dp);
        const double step = std::sqrt(dp.u * dp.u + dp.v * dp.v +
                                      M * M * (dp.ux * dp.ux + dp.uy * dp.uy + dp.vx * dp.vx +
                                               dp.vy * dp.vy));
        if (!std::isfinite(step))
            break;
        if (step < s_.convergence_px) {
            r.converged = true;
            break;
        }
    }
    r.warp = p;
    r.zncc = zncc;
    return r;
}

double SubsetCorrelator::integer_search(int x0, int y0, double gu, double gv, int radius, int& bu,
                                        int& bv) {
    const int M = half_;
    bu = static_cast<int>(std::lround(gu));
    bv = static_cast<int>(std::lround(gv));
    if (!prepare_reference(x0, y0))
        return -1;
    const int cu = bu, cv = bv;
    double best = -2;
    const double n = static_cast<double>(f_.size());
    for (int dv = cv - radius; dv <= cv + radius; ++dv)
        for (int du = cu - radius; du <= cu + radius; ++du) {
            const int xa = x0 - M + du, ya = y0 - M + dv;
            if (xa < 0 || ya < 0 || xa + 2 * M >= def_.width || ya + 2 * M >= def_.height)
                continue;
            double s = 0, s2 = 0, sf = 0;
            size_t i = 0;
            for (int dy = 0; dy <= 2 * M; ++dy) {
                const float* g = def_.row(ya + dy) + xa;
                for (int dx = 0; dx <= 2 * M; ++dx, ++i) {
                    s += g[dx];
                    s2 += double(g[dx]) * g[dx];
                    sf += double(g[dx]) * f_[i];
                }
            }
            const double var = s2 - s * s / n;
            if (var <= 0)
                continue;
            const double c = sf / (std::sqrt(var) * fnorm_); // f_ has zero mean
            if (c > best) {
                best = c;
                bu = du;
                bv = dv;
            }
        }
    return best;
}

SubsetResult SubsetCorrelator::search_and_refine(int x0, int y0, double gu, double gv, int radius) {
    int du = 0, dv = 0;
    const double c = integer_search(x0, y0, gu, gv, radius, du, dv);
    if (c < -1) {
        SubsetResult r;
        return r;
    }
    Warp w;
    w.u = du;
    w.v = dv;
    return refine(x0, y0, w);
}

} // namespace mush::analysis
