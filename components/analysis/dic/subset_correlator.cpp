#include "dic/subset_correlator.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

namespace mush::analysis {

void reference_gradients(const BSplineImage& sp, Image& gx, Image& gy) {
    gx = Image(sp.width(), sp.height());
    gy = Image(sp.width(), sp.height());
#pragma omp parallel for schedule(static)
    for (int y = 0; y < sp.height(); ++y)
        for (int x = 0; x < sp.width(); ++x) {
            float v;
            sp.value_gradient(static_cast<float>(x), static_cast<float>(y), v, gx.at(x, y),
                              gy.at(x, y));
        }
}

SubsetCorrelator::SubsetCorrelator(const Image& ref, const Image& ref_gx, const Image& ref_gy,
                                   const Image& def, const BSplineImage& def_spline,
                                   const DicSettings& s)
    : ref_(ref), gx_(ref_gx), gy_(ref_gy), def_(def), defs_(def_spline), s_(s),
      half_(s.subset / 2) {
    const size_t n = static_cast<size_t>(s.subset) * s.subset;
    f_.resize(n);
    J_.resize(6 * n);
    line_.resize(s.subset);
    scratch_.resize(10 * static_cast<size_t>(s.subset));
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
    double Hs[21] = {};
    std::fill(sumJ_, sumJ_ + 6, 0.0);
    i = 0;
    for (int dy = -M; dy <= M; ++dy) {
        float Hr[21] = {};
        float Jr[6] = {};
        for (int dx = -M; dx <= M; ++dx, ++i) {
            f_[i] = static_cast<float>(f_[i] - mean);
            ss += double(f_[i]) * f_[i];
            const float gx = gx_.at(x0 + dx, y0 + dy), gy = gy_.at(x0 + dx, y0 + dy);
            float* J = &J_[6 * i];
            J[0] = gx;
            J[1] = gx * dx;
            J[2] = gx * dy;
            J[3] = gy;
            J[4] = gy * dx;
            J[5] = gy * dy;
            for (int a = 0, t = 0; a < 6; ++a) {
                Jr[a] += J[a];
                for (int b = a; b < 6; ++b, ++t)
                    Hr[t] += J[a] * J[b];
            }
        }
        for (int t = 0; t < 21; ++t)
            Hs[t] += Hr[t];
        for (int a = 0; a < 6; ++a)
            sumJ_[a] += Jr[a];
    }
    Eigen::Matrix<double, 6, 6> H;
    for (int a = 0, t = 0; a < 6; ++a)
        for (int b = a; b < 6; ++b, ++t)
            H(a, b) = H(b, a) = Hs[t];
    // sum_i J_i f_i, needed by the one-pass residual below.
    std::fill(sumJf_, sumJf_ + 6, 0.0);
    for (size_t k = 0; k < f_.size(); ++k)
        for (int a = 0; a < 6; ++a)
            sumJf_[a] += double(J_[6 * k + a]) * f_[k];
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
        // One pass over the subset gathers everything the ZNSSD step needs:
        //   b = sum J (f - s (g - gm)) = sum J f - s (sum J g - gm sum J),  s = |f| / |g - gm|.
        double sg = 0, sgg = 0, sfg = 0, sJg[6] = {0, 0, 0, 0, 0, 0};
        size_t i = 0;
        for (int dy = -M; dy <= M; ++dy) {
            // Along a subset row the warped position advances by a constant vector. Positions
            // are kept relative to the (integer) subset centre: float has 1e-5 px resolution
            // there, but only 2e-4 px at x = 2000 px.
            const float rx0 = static_cast<float>((-M) * (1 + p.ux) + p.uy * dy + p.u);
            const float ry0 = static_cast<float>(dy + p.v + p.vx * -M + p.vy * dy);
            const float ax = static_cast<float>(1 + p.ux), ay = static_cast<float>(p.vx);
            float rg = 0, rgg = 0, rfg = 0, rJg[6] = {0, 0, 0, 0, 0, 0};
            const float* fr = &f_[i];
            const float* Jr = &J_[6 * i];
            float* line = line_.data();
            defs_.values_along_line(x0, y0, rx0, ry0, ax, ay, N, line, scratch_.data());
            for (int k = 0; k < N; ++k) {
                const float g = line[k];
                rg += g;
                rgg += g * g;
                rfg += fr[k] * g;
                const float* J = Jr + 6 * k;
                for (int q = 0; q < 6; ++q)
                    rJg[q] += J[q] * g;
            }
            sg += rg;
            sgg += rgg;
            sfg += rfg;
            for (int q = 0; q < 6; ++q)
                sJg[q] += rJg[q];
            i += N;
        }
        const double gmean = sg / static_cast<double>(n);
        const double gss = sgg - sg * gmean;
        const double gnorm = std::sqrt(std::max(0.0, gss));
        if (gnorm < 1e-6 * n) {
            r.warp = p;
            return r;
        }
        const double scale = fnorm_ / gnorm;
        double b[6];
        for (int q = 0; q < 6; ++q)
            b[q] = sumJf_[q] - scale * (sJg[q] - gmean * sumJ_[q]);
        // ZNSSD = sum (f - s (g - gm))^2 = |f|^2 - 2 s sum f g + s^2 |g - gm|^2 (sum f = 0)
        const double znssd = fnorm_ * fnorm_ - 2 * scale * sfg + scale * scale * gss;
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
