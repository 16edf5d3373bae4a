#include "lammps_disk_run.hpp"

#include "common/error.hpp"
#include "common/run_directory.hpp"
#include "engine/lammps_instance.hpp"

#include <lammps/library.h>

#include <algorithm>
#include <cstdio>

namespace mush::bench {

namespace {
std::string num(double v) {
    char buf[40];
    std::snprintf(buf, sizeof buf, "%.17g", v);
    return buf;
}
} // namespace

LammpsDiskRun run_lammps_disks(const mush::dem::Simulation& pack, long warmup, long steps,
                               const std::string& log_path) {
    const auto& B = pack.bodies();
    const auto& C = pack.circles();
    const auto& par = pack.parameters();
    const auto& law = par.contact;
    const size_t n = B.size();
    if (C.size() != n)
        throw InputError("LAMMPS bench: the pack must be disks (one circle per body)");
    if (law.plastic || law.rolling > 0 || law.wall_rolling > 0 || par.local_damping > 0)
        throw InputError("LAMMPS bench: gran/hooke/history runs the linear law without rolling "
                         "resistance or local damping only");
    const auto& W = pack.walls();
    if (W.size() != 4)
        throw InputError("LAMMPS bench: expected the pack's four box walls");
    const double x_lo = W[3].a.x(), x_hi = W[1].a.x(), y_lo = W[0].a.y(), y_hi = W[2].a.y();
    const double r_max = *std::max_element(C.radius.begin(), C.radius.end());
    double r_mean = 0;
    for (double r : C.radius)
        r_mean += r / double(n);
    const double skin = par.skin > 0 ? par.skin : 0.3 * r_mean; // mush's Verlet skin

    mush::dem_lammps::LammpsInstance lmp(log_path);
    void* h = lmp.handle();
    const double m = 2 * r_max; // box margin outside the walls
    lmp.commands({
        "units si",
        "dimension 2",
        "atom_style sphere",
        "atom_modify map array", // for gathering by tag; LAMMPS's default spatial sort stays on
        "boundary f f p",
        "comm_modify vel yes",
        "newton off",
        "region box block " + num(x_lo - m) + " " + num(x_hi + m) + " " + num(y_lo - m) + " " +
            num(y_hi + m) + " " + num(-r_max) + " " + num(r_max) + " units box",
        "create_box 1 box",
    });
    std::vector<int> tag(n), type(n, 1), image(n, lammps_encode_image_flags(0, 0, 0));
    std::vector<double> x(3 * n, 0.0), v(3 * n, 0.0), omega(3 * n, 0.0);
    for (size_t i = 0; i < n; ++i) {
        tag[i] = int(i + 1);
        x[3 * i] = B.position[i].x();
        x[3 * i + 1] = B.position[i].y();
        v[3 * i] = B.velocity[i].x();
        v[3 * i + 1] = B.velocity[i].y();
        omega[3 * i + 2] = B.angular_velocity[i];
    }
    if (lammps_create_atoms(h, int(n), tag.data(), type.data(), x.data(), v.data(), image.data(),
                            1) != int(n))
        throw RuntimeFailure("LAMMPS created fewer atoms than the " + std::to_string(n) + " disks");
    std::vector<double> radius(C.radius), mass(B.mass);
    lammps_scatter_atoms(h, const_cast<char*>("radius"), 1, 1, radius.data());
    lammps_scatter_atoms(h, const_cast<char*>("rmass"), 1, 1, mass.data());
    lammps_scatter_atoms(h, const_cast<char*>("omega"), 1, 3, omega.data());
    lmp.command("# the mass of each disk is rho pi r^2 t (t = " + num(par.thickness) +
                " m), set per atom (rmass) as in mush; stiffnesses are N/m as in mush");

    // gran/hooke/history: Kn Kt gamma_n gamma_t xmu dampflag (no damping: mush's law has none).
    const std::string grain = num(law.kn_elastic) + " " + num(law.kn_elastic / law.kappa) +
                              " 0 0 " + num(law.friction) + " 0";
    const std::string wall = num(law.kn_wall) + " " + num(law.kn_wall / law.kappa) + " 0 0 " +
                             num(law.wall_friction) + " 0";
    lmp.commands({
        "pair_style gran/hooke/history " + grain,
        "pair_coeff * *",
        "fix walls_x all wall/gran hooke/history " + wall + " xplane " + num(x_lo) + " " +
            num(x_hi),
        "fix walls_y all wall/gran hooke/history " + wall + " yplane " + num(y_lo) + " " +
            num(y_hi),
        "fix integrate all nve/sphere disc",
        "fix planar all enforce2d",
        "compute contacts all contact/atom",
        "timestep " + num(pack.dt()),
        "neighbor " + num(skin) + " bin",
        "neigh_modify delay 0 every 1 check yes",
        "thermo_style custom step atoms ke",
        "thermo 0",
    });
    LammpsDiskRun out;
    out.version = lmp.version();
    lmp.command("run " + std::to_string(warmup) + " post no"); // setup, neighbour list, history
    const double builds0 = lammps_get_thermo(h, const_cast<char*>("nbuild"));
    const double t0 = mush::wall_seconds();
    lmp.command("run " + std::to_string(steps) + " pre no post no");
    out.seconds = mush::wall_seconds() - t0;
    out.steps = steps;
    out.neighbour_builds = long(lammps_get_thermo(h, const_cast<char*>("nbuild")) - builds0 + 0.5);
    out.particle_steps_per_s = double(n) * double(steps) / out.seconds;

    lammps_gather_atoms(h, const_cast<char*>("x"), 1, 3, x.data());
    lammps_gather_atoms(h, const_cast<char*>("v"), 1, 3, v.data());
    lammps_gather_atoms(h, const_cast<char*>("omega"), 1, 3, omega.data());
    out.state.position.resize(n);
    out.state.velocity.resize(n);
    out.state.angular_velocity.resize(n);
    for (size_t i = 0; i < n; ++i) {
        out.state.position[i] = {x[3 * i], x[3 * i + 1]};
        out.state.velocity[i] = {v[3 * i], v[3 * i + 1]};
        out.state.angular_velocity[i] = omega[3 * i + 2];
    }
    const int n_local = *static_cast<int*>(lammps_extract_global(h, "nlocal"));
    auto* c = static_cast<double*>(
        lammps_extract_compute(h, "contacts", LMP_STYLE_ATOM, LMP_TYPE_VECTOR));
    double sum = 0;
    for (int i = 0; c && i < n_local; ++i)
        sum += c[i];
    out.contacts = long(sum / 2 + 0.5);
    out.input = lmp.history();
    return out;
}

} // namespace mush::bench
