#pragma once
// What mush-darcy needs to know about the liquid and the lattice (SI throughout). The lattice is
// the LBM's: nx x ny nodes, spacing dx, node (x, y) centred at ((x+1/2) dx, (y+1/2) dx), arrays
// row-major [y][x], vectors interleaved [2*(y*nx+x)+c].
#include "darcy/permeability.hpp"

#include <array>
#include <cstddef>
#include <functional>
#include <string>

namespace mush::darcy {

// What lies beyond an edge, with the LBM's names (docs/lbm.md) and their Darcy meaning:
//   Wall      no mixture flux through the edge
//   Periodic  the opposite edge (both edges of an axis must say so)
//   Outflow   open: pressure change 0 at the edge face
//   Pressure  pressure change = edge value (Pa) at the edge face   (LBM: zou-he-pressure)
//   Velocity  mixture flux along +x (west/east) or +y (south/north) = edge value (m/s)
//             (LBM: zou-he-velocity, west/east only there)
// The pressure of an open or pressure edge holds on the edge face, half a spacing beyond the
// boundary nodes (the LBM's Zou-He holds it on the boundary nodes themselves).
enum class Edge { Wall, Periodic, Outflow, Pressure, Velocity };
Edge parse_edge(const std::string& lbm_name);
const char* edge_name(Edge e);

// How the permeability of a face between two nodes is formed (see Solver::face_permeability).
enum class FaceMean { Harmonic, Arithmetic };

enum class LinearSolver { Automatic, Direct, ConjugateGradient };
LinearSolver parse_linear_solver(const std::string& name);

struct Parameters {
    size_t nx = 0, ny = 0;
    double dx = 40e-6;          // m
    double dt = 6.66e-4;        // s, one coupling step
    double rho0 = 2948;         // kg/m^3, liquid density (body force, density output)
    double viscosity = 1.99e-3; // Pa s
    double thickness = 180e-6;  // m, out of plane: forces per node are for this depth
    // Liquid bulk modulus K_f (Pa) in the storage term phi/K_f dp/dt; 0: incompressible (the
    // elliptic problem each step; a 1e-12 relative storage keeps closed boxes solvable).
    double bulk_modulus = 0;
    // A node that the solid zone or a fixed wall uncovers (covers) during the run brings (takes)
    // liquid: true evens that mass out over all liquid nodes, as mush-lbm's lbm.node_conversion
    // = conserve-mass, so a closed sample that dilates sucks. Needs a compressible storage.
    bool conserve_mass_on_conversion = true;
    Permeability permeability = Permeability::kozeny_carman(104e-6, 180);
    // Permeability of nodes with no solid (m^2). 0: infinite (the Stokes-free limit: connected
    // pure-liquid nodes share one pressure, no resistance, no force there).
    double liquid_permeability = 0;
    FaceMean face_mean = FaceMean::Harmonic;
    std::array<Edge, 4> edges = {Edge::Wall, Edge::Wall, Edge::Wall, Edge::Wall}; // W E S N
    std::array<double, 4> edge_value = {0, 0, 0, 0};
    std::array<double, 2> body_acceleration = {0, 0}; // m/s^2 on the liquid
    // Hele-Shaw gap h (m) of the cell; 0: off. The through-thickness wall friction
    // -12 mu u_f / h^2 on the liquid (per liquid volume) adds 12 / (phi h^2) to 1/k and drags
    // the liquid carried by the solid (Solver::hele_shaw_resistance, docs/darcy.md).
    double hele_shaw_gap = 0;
    LinearSolver linear_solver = LinearSolver::Automatic;
    // Relative residual of the conjugate gradient. 1e-8 against 1e-12, 49 moving disks in a closed
    // box at the lattice bulk modulus over 1500 steps: node forces within 2.0e-8 of the largest,
    // pressures within 2.2e-8, 9.7 Jacobi-CG iterations a step instead of 15.0. The error does
    // not grow from step to step (each solve is of the whole system from the last pressure); the
    // liquid's mass, whose balance is the residual, drifts by 1.3e-9 over 1000 steps of a disk
    // crossing a closed box (1e-13 at 1e-12).
    double cg_tolerance = 1e-8;
    // Automatic: a factorisation used as CG preconditioner is refreshed when diag(A) has changed
    // by more than this (relative) since it was computed (PressureSystem).
    double refactor_tolerance = 0.05;
    std::function<void(const std::string&)> warn;
};

} // namespace mush::darcy
