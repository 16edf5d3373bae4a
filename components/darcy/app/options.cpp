#include "app/options.hpp"

#include "common/error.hpp"
#include "exchange/endpoint.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>

namespace mush::darcy::app {

namespace {
const std::vector<std::string> edge_choices = {"wall", "periodic", "outflow", "zou-he-pressure",
                                               "zou-he-velocity"};
// Keys of mush-lbm that have no meaning for a Darcy liquid.
const std::vector<std::string> lbm_only = {
    "lbm.collision",      "lbm.trt_magic",     "lbm.mrt_s_e",       "lbm.mrt_s_eps",
    "lbm.incompressible", "lbm.psm_weighting", "lbm.solid_operator"};
} // namespace

Options declare() {
    Options o("mush-darcy",
              "A continuum (Darcy) liquid in the porous solid, on the LBM's lattice and exchange\n"
              "schema: plays the LBM role under mush-couple ([components] lbm = mush-darcy).\n"
              "  mush-darcy [config.ini...] [--section.key=value...] --out=DIR\n"
              "  mush-darcy validate [case...] [--exact]");
    o.text("out", "darcy-run", "run directory (created)");
    exchange::declare_coupling_options(o);
    // the LBM's keys (defaults as mush-lbm: the paper's simulation B, Table 4)
    o.integer("lbm.nx", 200, "1", "nodes along x", 1, 100000)
        .integer("lbm.ny", 100, "1", "nodes along y", 1, 100000)
        .real("lbm.dx", 40e-6, "m", "lattice spacing", 0, 1, true)
        .real("lbm.dt", 6.66e-4, "s", "time step (one coupling step)", 0, 1e6, true)
        .real("lbm.rho0", 2948, "kg/m^3",
              "liquid density (body force, density output, lattice "
              "bulk modulus)",
              0, 1e6, true)
        .real("lbm.viscosity", 1.99e-3, "Pa s", "dynamic viscosity mu in Darcy's law", 0, 1e6, true)
        .real("lbm.thickness", 180e-6, "m", "out-of-plane thickness t (forces per node for it)", 0,
              1e3, true)
        .text("lbm.collision", "trt", "mush-lbm only: collision operator (not used here)",
              {"bgk", "trt", "mrt"})
        .real("lbm.trt_magic", 3.0 / 16.0, "1", "mush-lbm only: TRT magic parameter (not used)", 0,
              10, true)
        .real("lbm.mrt_s_e", 1.64, "1/step", "mush-lbm only: MRT energy rate (not used)", 0, 2,
              true)
        .real("lbm.mrt_s_eps", 1.54, "1/step", "mush-lbm only: MRT energy-square rate (not used)",
              0, 2, true)
        .flag("lbm.incompressible", false,
              "mush-lbm only: He & Luo equilibrium (not used; see darcy.storage)")
        .text("lbm.psm_weighting", "noble-torczynski", "mush-lbm only: PSM weighting (not used)",
              {"noble-torczynski", "eps"})
        .text("lbm.solid_operator", "original", "mush-lbm only: PSM solid operator (not used)",
              {"original", "superposition", "modified"})
        .text("lbm.edge_west", "wall", "west edge", edge_choices)
        .text("lbm.edge_east", "wall", "east edge", edge_choices)
        .text("lbm.edge_south", "wall", "south edge", edge_choices)
        .text("lbm.edge_north", "wall", "north edge", edge_choices)
        .real("lbm.edge_west_value", 0, "Pa or m/s",
              "zou-he edge: pressure change (Pa) or mixture flux along +x (m/s)")
        .real("lbm.edge_east_value", 0, "Pa or m/s",
              "zou-he edge: pressure change (Pa) or mixture flux along +x (m/s)")
        .real("lbm.edge_south_value", 0, "Pa or m/s",
              "pressure edge: pressure change (Pa); velocity edge: mixture flux along +y (m/s)")
        .real("lbm.edge_north_value", 0, "Pa or m/s",
              "pressure edge: pressure change (Pa); velocity edge: mixture flux along +y (m/s)")
        .text("lbm.node_conversion", "conserve-mass",
              "liquid of a node that the solid zone or a fixed wall uncovers or covers during "
              "the run: conserve-mass (taken from / given to all liquid nodes as one pressure "
              "shift: a closed sample that dilates sucks; needs darcy.storage other than "
              "incompressible) or neighbour-density (the new node at its neighbours' pressure, "
              "the lost node's liquid gone)",
              {"conserve-mass", "neighbour-density"})
        .real("lbm.body_ax", 0, "m/s^2", "body acceleration on the liquid, x")
        .real("lbm.body_ay", 0, "m/s^2", "body acceleration on the liquid, y")
        .real("lbm.hele_shaw_gap", 0, "m",
              "cell gap h: through-thickness wall friction -12 mu u / h^2 on the liquid, "
              "1/k_eff = 1/k + 12/(phi h^2) (Hele-Shaw; 0: off)",
              0, 1e3);
    // the Darcy liquid's own keys
    o.text("darcy.permeability", "kozeny-carman", "local permeability model k(eps)",
           {"kozeny-carman", "table"})
        .real("darcy.kozeny_constant", 180, "1",
              "C in k = d^2 (1-eps)^3 / (C eps^2) (180: Carman; 146-235 fit Sangani-Acrivos disk "
              "arrays over eps 0.1-0.6)",
              0, 1e6, true)
        .real("darcy.grain_diameter", 104e-6, "m",
              "grain diameter d the liquid sees (default: sample C's 130 um times the "
              "hydrodynamic radius 0.8)",
              0, 1, true)
        .text("darcy.permeability_table", "",
              "table: file of 'solid_fraction k_over_d2' rows (empty: the LBM's own "
              "permeability runs, components/darcy/data/lbm_permeability_square_array.dat)")
        .real("darcy.max_solid_fraction", 0.99, "1",
              "eps is clamped to this in k(eps): a full node still leaks (its pressure is "
              "defined)",
              0, 1, true)
        .text("darcy.pure_liquid", "pore",
              "nodes without solid: pore (k = dx^2/12, a one-node gap of plane Poiseuille flow), "
              "stokes-free (no resistance: one pressure per connected liquid region), "
              "permeability (darcy.liquid_permeability)",
              {"pore", "stokes-free", "permeability"})
        .real("darcy.liquid_permeability", 1e-10, "m^2",
              "permeability of nodes without solid for darcy.pure_liquid = permeability; also "
              "the cap on k(eps) at small eps",
              0, 1e3, true)
        .text("darcy.face_permeability", "arithmetic",
              "permeability of a face between two nodes: arithmetic (the liquid of a nearly solid "
              "node leaves through the pore beside it) or harmonic (half cells in series)",
              {"arithmetic", "harmonic"})
        .text("darcy.storage", "lbm-lattice",
              "liquid compressibility: lbm-lattice (K_f = rho0 c_s^2, c_s = dx/(sqrt3 dt): the "
              "LBM's own), bulk-modulus (darcy.bulk_modulus), incompressible (elliptic each step)",
              {"lbm-lattice", "bulk-modulus", "incompressible"})
        .real("darcy.bulk_modulus", 4.0e10, "Pa",
              "liquid bulk modulus K_f for darcy.storage = bulk-modulus (liquid Al ~ 4e10 Pa)", 0,
              1e15, true)
        .text("darcy.linear_solver", "auto",
              "sparse solver: auto (conjugate gradient warm-started from the last pressure, "
              "Jacobi-preconditioned; a kept factorisation as preconditioner when Jacobi is not "
              "enough), direct (Eigen SimplicialLDLT every step), cg (the kept factorisation "
              "from the start: LDLT up to 2e4 unknowns, incomplete Cholesky above)",
              {"auto", "direct", "cg"})
        .real("darcy.cg_tolerance", 1e-8, "1",
              "relative residual of the conjugate gradient (1e-8: node forces within 2e-8 of the "
              "largest against a 1e-12 solve, 35% fewer iterations)",
              0, 1, true)
        .real("darcy.refactor_tolerance", 0.05, "1",
              "a factorisation kept as CG preconditioner is recomputed when diag(A) has changed "
              "by more than this (RMS relative change over the unknowns) since it was made",
              0, 1e6, true);
    // standalone runs: the LBM's keys, of which channel and disk_array run here
    o.text("run.case", "channel",
           "what to simulate (cylinder, moving_disk: mush-lbm only, refused)",
           {"channel", "cylinder", "disk_array", "moving_disk"})
        .integer("run.steps", 1000, "1", "time steps", 0, 1000000000)
        .integer("run.output_every", 100, "1", "steps between field outputs", 1, 1000000000)
        .integer("run.checkpoint_every", 0, "1", "steps between checkpoints (0: only at the end)",
                 0, 1000000000)
        .text("run.restart", "", "checkpoint file to continue from (empty: start at rest)");
    o.real("channel.inlet_velocity", 0, "m/s",
           "peak of a parabolic inflow through the west edge column (moving-wall nodes)")
        .real("channel.lid_velocity", 0, "m/s",
              "north row sliding at this speed (no effect on a "
              "Darcy liquid: it carries no shear)");
    o.real("cylinder.x", 0.2e-3, "m", "mush-lbm only")
        .real("cylinder.y", 0.2e-3, "m", "mush-lbm only")
        .real("cylinder.radius", 0.05e-3, "m", "mush-lbm only", 0, 1e3, true)
        .text("cylinder.representation", "psm", "mush-lbm only", {"psm", "bounce-back"});
    o.text("disks.source", "formula", "solid fraction of the disk array", {"formula", "hdf5"})
        .real("disks.solid_fraction", 0.3, "1", "formula: area fraction of disks", 0, 0.78)
        .integer("disks.per_side", 1, "1", "formula: disks per side of the square array", 1, 10000)
        .text("disks.file", "", "hdf5: file holding the solid fraction [ny, nx]")
        .text("disks.dataset", "solid_fraction", "hdf5: dataset name");
    o.real("moving_disk.radius", 0.4e-3, "m", "mush-lbm only", 0, 1e3, true)
        .real("moving_disk.vx", 1e-5, "m/s", "mush-lbm only")
        .real("moving_disk.vy", 0, "m/s", "mush-lbm only");
    return o;
}

Parameters parameters(const Options& o, Log& log) {
    Parameters p;
    p.nx = static_cast<size_t>(o.get_integer("lbm.nx"));
    p.ny = static_cast<size_t>(o.get_integer("lbm.ny"));
    p.dx = o.get_real("lbm.dx");
    p.dt = o.get_real("lbm.dt");
    p.rho0 = o.get_real("lbm.rho0");
    p.viscosity = o.get_real("lbm.viscosity");
    p.thickness = o.get_real("lbm.thickness");
    p.edges = {parse_edge(o.get_text("lbm.edge_west")), parse_edge(o.get_text("lbm.edge_east")),
               parse_edge(o.get_text("lbm.edge_south")), parse_edge(o.get_text("lbm.edge_north"))};
    p.edge_value = {o.get_real("lbm.edge_west_value"), o.get_real("lbm.edge_east_value"),
                    o.get_real("lbm.edge_south_value"), o.get_real("lbm.edge_north_value")};
    p.body_acceleration = {o.get_real("lbm.body_ax"), o.get_real("lbm.body_ay")};
    p.hele_shaw_gap = o.get_real("lbm.hele_shaw_gap");
    p.conserve_mass_on_conversion = o.get_text("lbm.node_conversion") == "conserve-mass";
    const double d = o.get_real("darcy.grain_diameter");
    if (o.get_text("darcy.permeability") == "table") {
        std::string file = o.get_text("darcy.permeability_table");
        if (file.empty())
            file = std::string(MUSH_DARCY_DATA_DIR) + "/lbm_permeability_square_array.dat";
        p.permeability = Permeability::table(file, d);
    } else {
        if (!o.get_text("darcy.permeability_table").empty())
            throw InputError("darcy.permeability_table is set but darcy.permeability = "
                             "kozeny-carman; set darcy.permeability = table to use the table");
        p.permeability = Permeability::kozeny_carman(d, o.get_real("darcy.kozeny_constant"));
    }
    p.permeability.max_solid_fraction = o.get_real("darcy.max_solid_fraction");
    const std::string pure = o.get_text("darcy.pure_liquid");
    p.liquid_permeability = pure == "pore"          ? p.dx * p.dx / 12.0
                            : pure == "stokes-free" ? 0.0
                                                    : o.get_real("darcy.liquid_permeability");
    const std::string storage = o.get_text("darcy.storage");
    if (storage == "lbm-lattice") {
        const double cs2 = p.dx * p.dx / (3.0 * p.dt * p.dt);
        p.bulk_modulus = p.rho0 * cs2;
    } else if (storage == "bulk-modulus") {
        p.bulk_modulus = o.get_real("darcy.bulk_modulus");
    } else {
        p.bulk_modulus = 0;
    }
    p.face_mean = o.get_text("darcy.face_permeability") == "harmonic" ? FaceMean::Harmonic
                                                                      : FaceMean::Arithmetic;
    p.linear_solver = parse_linear_solver(o.get_text("darcy.linear_solver"));
    p.cg_tolerance = o.get_real("darcy.cg_tolerance");
    p.refactor_tolerance = o.get_real("darcy.refactor_tolerance");
    p.warn = [&log](const std::string& m) {
        std::fprintf(stderr, "mush-darcy: %s\n", m.c_str());
        log.line(m);
    };
    return p;
}

std::vector<std::string> unused_lbm_keys(const Options& o) {
    std::vector<std::string> out;
    for (const auto& k : lbm_only)
        if (o.source(k) != "default")
            out.push_back(k);
    return out;
}

} // namespace mush::darcy::app
