#include "dic/strain.hpp"

#include <cmath>
#include <limits>

namespace mush::analysis {

Eigen::Matrix2d right_stretch(const Eigen::Matrix2d& F) {
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(F.transpose() * F);
    const Eigen::Vector2d l = es.eigenvalues().cwiseMax(0.0).cwiseSqrt();
    return es.eigenvectors() * l.asDiagonal() * es.eigenvectors().transpose();
}

void compute_strains(DicField& f, int w) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
#pragma omp parallel for schedule(static)
    for (int j = 0; j < f.ny; ++j)
        for (int i = 0; i < f.nx; ++i) {
            const size_t k = f.index(i, j);
            f.exx[k] = f.eyy[k] = f.exy[k] = nan;
            if (!f.valid(k))
                continue;
            // Normal equations of u = a + b X + c Y (X, Y in px relative to the point).
            Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
            Eigen::Vector3d bu = Eigen::Vector3d::Zero(), bv = Eigen::Vector3d::Zero();
            int n = 0;
            for (int dj = -w; dj <= w; ++dj)
                for (int di = -w; di <= w; ++di) {
                    const int ii = i + di, jj = j + dj;
                    if (ii < 0 || jj < 0 || ii >= f.nx || jj >= f.ny)
                        continue;
                    const size_t q = f.index(ii, jj);
                    if (!f.valid(q))
                        continue;
                    const Eigen::Vector3d row(1.0, double(di) * f.step, double(dj) * f.step_y);
                    A += row * row.transpose();
                    bu += row * f.u[q];
                    bv += row * f.v[q];
                    ++n;
                }
            if (n < 3)
                continue;
            Eigen::FullPivLU<Eigen::Matrix3d> lu(A);
            if (!lu.isInvertible())
                continue;
            const Eigen::Vector3d cu = lu.solve(bu), cv = lu.solve(bv);
            Eigen::Matrix2d F;
            F << 1 + cu[1], cu[2], cv[1], 1 + cv[2];
            const Eigen::Matrix2d U = right_stretch(F);
            f.exx[k] = U(0, 0) - 1;
            f.eyy[k] = U(1, 1) - 1;
            f.exy[k] = U(0, 1);
        }
}

} // namespace mush::analysis
