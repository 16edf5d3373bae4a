#pragma once
// The sparse SPD system of one Darcy step, A p = b, kept from step to step: its sparsity pattern
// is built once per set of unknowns and couplings (the liquid nodes and their faces) and each step
// writes its values in place (no triplets, no sort, no reallocation); the solve reuses as much as
// the numbers allow:
//   direct      SimplicialLDLT, symbolic analysis once per pattern, numeric factorisation each step
//   automatic   conjugate gradient warm-started from the last pressure, Jacobi-preconditioned
//               (the lattice storage term makes A strongly diagonally dominant: a few iterations,
//               and the answer depends only on A, b and the last pressure, so restarts are
//               bitwise); when Jacobi needs more than `jacobi_iterations` (an incompressible or
//               stiff liquid) the same CG continues preconditioned by a factorisation of an
//               earlier A (LDLT up to direct_limit unknowns, incomplete Cholesky above), refreshed
//               only when A's diagonal has drifted by more than `refactor_tolerance` (RMS of the
//               relative change over the unknowns) since it was factorised, or the last solve
//               needed more than `refactor_iterations`
//   cg          the factorisation-preconditioned CG from the start
// The matrix is row-major with both triangles stored, so Eigen's CG runs its products on the
// OpenMP team for large systems (row-parallel: deterministic for any thread count).
#include "darcy/parameters.hpp"

#include <Eigen/SparseCore>

#include <cstddef>
#include <memory>
#include <utility>
#include <vector>

namespace mush::darcy {

struct SolveReport {
    int iterations = 0;          // CG iterations (0: direct)
    bool factorised = false;     // a factorisation was computed this step
    const char* method = "none"; // "direct", "cg-jacobi", "cg-factorisation"
};

class PressureSystem {
  public:
    struct Settings {
        LinearSolver solver = LinearSolver::Automatic;
        double cg_tolerance = 1e-12;
        double refactor_tolerance = 0.05; // RMS relative change of diag(A) before refactorising
        int jacobi_iterations = 60;       // beyond this Jacobi hands over to the factorisation
        int refactor_iterations = 25;     // a solve this long refreshes the factorisation
    };
    PressureSystem();
    ~PressureSystem();
    PressureSystem(const PressureSystem&) = delete;
    PressureSystem& operator=(const PressureSystem&) = delete;

    // Value slots of one coupling between unknowns u != v (indices into the value array).
    struct Coupling {
        long uu, vv, uv, vu;
    };

    // New pattern: n unknowns, the couplings (u, v) (duplicates allowed: they share slots).
    // Returns the slots of each pair in order; the diagonal slot of u is diagonal_slot(u).
    std::vector<Coupling> set_pattern(size_t n, const std::vector<std::pair<long, long>>& pairs);
    size_t size() const { return n_; }
    long diagonal_slot(long u) const { return diag_[static_cast<size_t>(u)]; }

    // Assembly into the kept matrix: zero() then add(slot, value) and rhs()[u] += ...
    void zero();
    double* values();
    Eigen::VectorXd& rhs() { return b_; }

    // Solves A x = b with x holding the initial guess; RuntimeFailure naming `step` on failure.
    SolveReport solve(const Settings& s, Eigen::VectorXd& x, long step);

  private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
    size_t n_ = 0;
    std::vector<long> diag_;
    Eigen::VectorXd b_;
};

} // namespace mush::darcy
