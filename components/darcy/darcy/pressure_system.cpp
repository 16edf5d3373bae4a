#include "darcy/pressure_system.hpp"

#include "common/error.hpp"

#include <Eigen/IterativeLinearSolvers>
#include <Eigen/SparseCholesky>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

namespace mush::darcy {

namespace {
constexpr size_t direct_limit = 20000; // unknowns above which the factorisation is incomplete

using ColMatrix = Eigen::SparseMatrix<double>;
// The same arrays read row by row: A is symmetric, so its CSC arrays are also its CSR arrays.
using RowMatrix = Eigen::SparseMatrix<double, Eigen::RowMajor>;
using RowMap = Eigen::Map<const RowMatrix>;

// A factorisation computed earlier, applied as it is (Eigen's preconditioner concept): the
// factorisation of a nearby matrix is an excellent preconditioner and costs one triangular solve
// pair per iteration instead of a numeric factorisation per step.
template <class Factorisation>
class FrozenPreconditioner {
  public:
    using StorageIndex = int;
    enum { ColsAtCompileTime = Eigen::Dynamic, MaxColsAtCompileTime = Eigen::Dynamic };
    void use(const Factorisation* f) { f_ = f; }
    template <class M>
    FrozenPreconditioner& analyzePattern(const M&) {
        return *this;
    }
    template <class M>
    FrozenPreconditioner& factorize(const M&) {
        return *this;
    }
    template <class M>
    FrozenPreconditioner& compute(const M&) {
        return *this;
    }
    Eigen::VectorXd solve(const Eigen::VectorXd& r) const { return f_->solve(r); }
    Eigen::ComputationInfo info() const { return Eigen::Success; }

  private:
    const Factorisation* f_ = nullptr;
};

using Ldlt = Eigen::SimplicialLDLT<ColMatrix>;

// Jacobi-preconditioned conjugate gradient on the kept CSR arrays, three passes over the vectors
// per iteration (A p with p.Ap; x, r and r.z, r.r; p = z + beta p) where Eigen's generic
// ConjugateGradient makes eight: on the storage-dominated Darcy matrix (15 iterations at 1e-12)
// this halves the solve (bench_darcy). Reductions are summed per fixed block of rows and then
// in block order, so the result is the same for any number of threads (the blocks would run on
// the OpenMP team above `parallel_rows`).
class JacobiCg {
  public:
    static constexpr long block = 4096;
    // OpenMP off for now: with 2 threads bench_darcy 500 x 400 measured 317 ms/step against
    // 43 ms with one (shared VM, not yet understood); the blocks still fix the summation order.
    static constexpr long parallel_rows = std::numeric_limits<long>::max();

    // Solves A x = b (x: the initial guess) to ||r|| <= tol ||b||, at most max_it iterations.
    // Returns the iterations, or -1 when max_it was reached first.
    int solve(const ColMatrix& A, const Eigen::VectorXd& b, Eigen::VectorXd& x, double tol,
              int max_it) {
        const long n = A.rows();
        const int* outer = A.outerIndexPtr();
        const int* inner = A.innerIndexPtr();
        const double* val = A.valuePtr();
        const long blocks = (n + block - 1) / block;
        const bool par = n > parallel_rows;
        inv_d_.resize(n);
        r_.resize(n);
        p_.resize(n);
        ap_.resize(n);
        part_.assign(static_cast<size_t>(3 * blocks), 0.0);
        double* __restrict xr = x.data();
        const double* __restrict br = b.data();
        double* __restrict r = r_.data();
        double* __restrict p = p_.data();
        double* __restrict ap = ap_.data();
        double* __restrict inv_d = inv_d_.data();
        double* part = part_.data();
        // The matrix is symmetric: row i of the CSR arrays is column i of the CSC ones. Rows of
        // at most 4 couplings (every node its own unknown) are copied to a fixed-width layout,
        // diagonal + 4 (column, value) pairs padded with zeros: a branch-free product.
        bool fixed = true;
        for (long i = 0; i < n && fixed; ++i)
            fixed = outer[i + 1] - outer[i] <= 5;
        if (fixed) {
            diag_.resize(n);
            ell_col_.resize(static_cast<size_t>(4 * n));
            ell_val_.resize(static_cast<size_t>(4 * n));
#pragma omp parallel for schedule(static) if (par)
            for (long i = 0; i < n; ++i) {
                int c = 0;
                diag_[i] = 0;
                for (int e = outer[i]; e < outer[i + 1]; ++e) {
                    if (inner[e] == i) {
                        diag_[i] = val[e];
                    } else {
                        ell_col_[4 * i + c] = inner[e];
                        ell_val_[4 * i + c] = val[e];
                        ++c;
                    }
                }
                for (; c < 4; ++c) {
                    ell_col_[4 * i + c] = static_cast<int>(i);
                    ell_val_[4 * i + c] = 0;
                }
            }
        }
        const double* __restrict dg = diag_.data();
        const int* __restrict ec = ell_col_.data();
        const double* __restrict ev = ell_val_.data();
        const auto row_times = [&](long i, const double* v) {
            if (fixed)
                return dg[i] * v[i] + ev[4 * i] * v[ec[4 * i]] + ev[4 * i + 1] * v[ec[4 * i + 1]] +
                       ev[4 * i + 2] * v[ec[4 * i + 2]] + ev[4 * i + 3] * v[ec[4 * i + 3]];
            double s = 0;
            for (int k = outer[i]; k < outer[i + 1]; ++k)
                s += val[k] * v[inner[k]];
            return s;
        };
        const auto sum_parts = [&](int which) {
            double s = 0;
            for (long k = 0; k < blocks; ++k)
                s += part[3 * k + which];
            return s;
        };
        // r = b - A x, z = r / diag, p = z; r.z, r.r, b.b
#pragma omp parallel for schedule(static) if (par)
        for (long k = 0; k < blocks; ++k) {
            double rz = 0, rr = 0, bb = 0;
            for (long i = k * block; i < std::min(n, (k + 1) * block); ++i) {
                double d = 0;
                for (int e = outer[i]; e < outer[i + 1]; ++e)
                    if (inner[e] == i)
                        d = val[e];
                inv_d[i] = d != 0 ? 1.0 / d : 1.0;
                r[i] = br[i] - row_times(i, xr);
                p[i] = inv_d[i] * r[i];
                rz += r[i] * p[i];
                rr += r[i] * r[i];
                bb += br[i] * br[i];
            }
            part[3 * k] = rz;
            part[3 * k + 1] = rr;
            part[3 * k + 2] = bb;
        }
        double rz = sum_parts(0), rr = sum_parts(1);
        const double bb = sum_parts(2);
        const double threshold = tol * tol * bb;
        if (bb == 0) {
            x.setZero();
            return 0;
        }
        for (int it = 0; it < max_it; ++it) {
            if (rr <= threshold)
                return it;
#pragma omp parallel for schedule(static) if (par)
            for (long k = 0; k < blocks; ++k) {
                double pap = 0;
                for (long i = k * block; i < std::min(n, (k + 1) * block); ++i) {
                    ap[i] = row_times(i, p);
                    pap += p[i] * ap[i];
                }
                part[3 * k] = pap;
            }
            const double pap = sum_parts(0);
            if (!(pap > 0) || !std::isfinite(pap))
                return -1; // breakdown (round-off at a far tighter residual than asked)
            const double alpha = rz / pap;
#pragma omp parallel for schedule(static) if (par)
            for (long k = 0; k < blocks; ++k) {
                double rz_k = 0, rr_k = 0;
                for (long i = k * block; i < std::min(n, (k + 1) * block); ++i) {
                    xr[i] += alpha * p[i];
                    r[i] -= alpha * ap[i];
                    rz_k += r[i] * r[i] * inv_d[i];
                    rr_k += r[i] * r[i];
                }
                part[3 * k] = rz_k;
                part[3 * k + 1] = rr_k;
            }
            const double rz_new = sum_parts(0);
            rr = sum_parts(1);
            const double beta = rz_new / rz;
            rz = rz_new;
#pragma omp parallel for schedule(static) if (par)
            for (long i = 0; i < n; ++i)
                p[i] = inv_d[i] * r[i] + beta * p[i];
        }
        return rr <= threshold ? max_it : -1;
    }

  private:
    std::vector<double> inv_d_, r_, p_, ap_, part_, diag_, ell_val_;
    std::vector<int> ell_col_;
};
using Ichol = Eigen::IncompleteCholesky<double, Eigen::Lower, Eigen::AMDOrdering<int>>;
} // namespace

struct PressureSystem::Impl {
    ColMatrix A;
    // direct solve and the factorisation used as a preconditioner
    Ldlt ldlt;
    bool ldlt_analysed = false;
    Ichol ichol;
    bool ichol_analysed = false;
    bool have_factorisation = false;
    bool use_factorisation = false; // Jacobi was not enough for this pattern
    JacobiCg jacobi;
    int last_iterations = 0;
    Eigen::VectorXd factorised_diagonal; // diag(A) when the factorisation was made
    Eigen::ConjugateGradient<RowMatrix, Eigen::Lower | Eigen::Upper, FrozenPreconditioner<Ldlt>>
        cg_ldlt;
    Eigen::ConjugateGradient<RowMatrix, Eigen::Lower | Eigen::Upper, FrozenPreconditioner<Ichol>>
        cg_ichol;

    RowMap rows() const {
        return RowMap(A.rows(), A.cols(), A.nonZeros(), A.outerIndexPtr(), A.innerIndexPtr(),
                      A.valuePtr());
    }
    // RMS over the unknowns of the relative change of diag(A) since the factorisation: one node
    // at a grain's edge changing its permeability ten-fold leaves the preconditioner as good
    double diagonal_drift() const {
        double sum = 0;
        const Eigen::VectorXd now = A.diagonal();
        for (Eigen::Index i = 0; i < now.size(); ++i) {
            const double r = (now[i] - factorised_diagonal[i]) / factorised_diagonal[i];
            sum += r * r;
        }
        return now.size() ? std::sqrt(sum / double(now.size())) : 0.0;
    }
};

PressureSystem::PressureSystem() : impl_(std::make_unique<Impl>()) {}
PressureSystem::~PressureSystem() = default;

std::vector<PressureSystem::Coupling>
PressureSystem::set_pattern(size_t n, const std::vector<std::pair<long, long>>& pairs) {
    Impl& S = *impl_;
    n_ = n;
    std::vector<Eigen::Triplet<double>> t;
    t.reserve(n + 2 * pairs.size());
    for (size_t u = 0; u < n; ++u)
        t.emplace_back(static_cast<int>(u), static_cast<int>(u), 1.0);
    for (const auto& [u, v] : pairs) {
        t.emplace_back(static_cast<int>(u), static_cast<int>(v), 1.0);
        t.emplace_back(static_cast<int>(v), static_cast<int>(u), 1.0);
    }
    S.A.resize(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(n));
    S.A.setFromTriplets(t.begin(), t.end());
    S.A.makeCompressed();
    const int* outer = S.A.outerIndexPtr();
    const int* inner = S.A.innerIndexPtr();
    // slot of entry (row r, column c): column c's segment holds the rows in order
    auto slot = [&](long r, long c) {
        const int* b = inner + outer[c];
        const int* e = inner + outer[c + 1];
        return static_cast<long>(std::lower_bound(b, e, static_cast<int>(r)) - inner);
    };
    diag_.resize(n);
    for (size_t u = 0; u < n; ++u)
        diag_[u] = slot(static_cast<long>(u), static_cast<long>(u));
    std::vector<Coupling> out;
    out.reserve(pairs.size());
    for (const auto& [u, v] : pairs)
        out.push_back(
            {diag_[static_cast<size_t>(u)], diag_[static_cast<size_t>(v)], slot(u, v), slot(v, u)});
    b_.setZero(static_cast<Eigen::Index>(n));
    S.ldlt_analysed = S.ichol_analysed = S.have_factorisation = S.use_factorisation = false;
    S.last_iterations = 0;
    return out;
}

void PressureSystem::zero() {
    std::fill(impl_->A.valuePtr(), impl_->A.valuePtr() + impl_->A.nonZeros(), 0.0);
    b_.setZero(static_cast<Eigen::Index>(n_));
}

double* PressureSystem::values() {
    return impl_->A.valuePtr();
}

SolveReport PressureSystem::solve(const Settings& s, Eigen::VectorXd& x, long step) {
    Impl& S = *impl_;
    SolveReport rep;
    const auto fail = [&](const std::string& what) {
        throw RuntimeFailure("darcy step " + std::to_string(step) + ": " + what);
    };
    const bool small = n_ <= direct_limit;
    if (s.solver == LinearSolver::Direct) {
        if (!S.ldlt_analysed) {
            S.ldlt.analyzePattern(S.A);
            S.ldlt_analysed = true;
        }
        S.ldlt.factorize(S.A);
        if (S.ldlt.info() != Eigen::Success)
            fail("the pressure matrix is not positive definite (LDLT failed)");
        x = S.ldlt.solve(b_);
        rep.method = "direct";
        rep.factorised = true;
        return rep;
    }
    const RowMap A = S.rows();
    const long max_iterations = std::max<long>(1000, static_cast<long>(40 * std::sqrt(double(n_))));
    if (s.solver == LinearSolver::Automatic && !S.use_factorisation) {
        const Eigen::VectorXd guess = x;
        const int it = S.jacobi.solve(S.A, b_, x, s.cg_tolerance, s.jacobi_iterations);
        rep.method = "cg-jacobi";
        rep.iterations = it < 0 ? s.jacobi_iterations : it;
        if (it >= 0)
            return rep;
        // too stiff for Jacobi (it may even have diverged in round-off): from the guess again,
        // with a factorisation, for the rest of this pattern
        x = guess;
        S.use_factorisation = true;
    }
    const auto refactorise = [&] {
        if (small) {
            if (!S.ldlt_analysed) {
                S.ldlt.analyzePattern(S.A);
                S.ldlt_analysed = true;
            }
            S.ldlt.factorize(S.A);
            if (S.ldlt.info() != Eigen::Success)
                fail("the pressure matrix is not positive definite (LDLT failed)");
        } else {
            if (!S.ichol_analysed) {
                S.ichol.analyzePattern(S.A);
                S.ichol_analysed = true;
            }
            S.ichol.factorize(S.A);
            if (S.ichol.info() != Eigen::Success)
                fail("incomplete Cholesky of the pressure matrix failed");
        }
        S.factorised_diagonal = S.A.diagonal();
        S.have_factorisation = true;
        rep.factorised = true;
    };
    if (!S.have_factorisation || S.last_iterations > s.refactor_iterations ||
        S.diagonal_drift() > s.refactor_tolerance) {
        refactorise();
        if (small) { // a fresh complete factorisation: its answer is the solution
            x = S.ldlt.solve(b_);
            S.last_iterations = 0;
            rep.method = "direct";
            return rep;
        }
    }
    const Eigen::VectorXd guess = x;
    const auto run_cg = [&]() -> bool {
        int it = 0;
        bool ok = false;
        if (small) {
            S.cg_ldlt.preconditioner().use(&S.ldlt);
            S.cg_ldlt.setTolerance(s.cg_tolerance);
            S.cg_ldlt.setMaxIterations(max_iterations);
            S.cg_ldlt.compute(A);
            x = S.cg_ldlt.solveWithGuess(b_, x);
            it = static_cast<int>(S.cg_ldlt.iterations());
            ok = S.cg_ldlt.info() == Eigen::Success;
        } else {
            S.cg_ichol.preconditioner().use(&S.ichol);
            S.cg_ichol.setTolerance(s.cg_tolerance);
            S.cg_ichol.setMaxIterations(max_iterations);
            S.cg_ichol.compute(A);
            x = S.cg_ichol.solveWithGuess(b_, x);
            it = static_cast<int>(S.cg_ichol.iterations());
            ok = S.cg_ichol.info() == Eigen::Success;
        }
        rep.iterations += it;
        S.last_iterations = it;
        return ok;
    };
    rep.method = "cg-factorisation";
    if (run_cg())
        return rep;
    if (!rep.factorised) { // the old factorisation was too far off: a fresh one, once
        x = guess;
        refactorise();
        if (small) {
            x = S.ldlt.solve(b_);
            S.last_iterations = 0;
            rep.method = "direct";
            return rep;
        }
        if (run_cg())
            return rep;
    }
    fail("conjugate gradient did not reach " + std::to_string(s.cg_tolerance) + " in " +
         std::to_string(rep.iterations) + " iterations");
    return rep;
}

} // namespace mush::darcy
