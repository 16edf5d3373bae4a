// coupled.momentum: grains (the test DEM peer: free rigid disks) in the real LBM liquid, in a
// periodic box with no walls and no gravity. Whatever the liquid takes from the grains it must
// gain: the total momentum of grains plus liquid stays what the grains started with.
#include "common/h5io.hpp"
#include "test_support.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <unistd.h>

namespace fs = std::filesystem;

namespace {
// Runs the case in `scheme`; checks that grains plus liquid end with the grains' initial
// momentum, less (parallel scheme) the last step's forces, which the liquid has given and the
// grains have not yet taken.
void check_momentum(const std::string& scheme) {
    fs::path dir = fs::temp_directory_path() /
                   ("mush-coupled-momentum-" + scheme + "-" + std::to_string(getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir);
    const double dx = 4e-5, thickness = 180e-6, dt = 1e-4;
    std::ofstream(dir / "case.ini")
        << "[components]\ndem = " << (mush::test::bin_dir() / "peer-dem").string()
        << "\nlbm = " << (mush::test::bin_dir() / "mush-lbm").string()
        << "\n[coupling]\nsteps = 1000\nn_sub = 10\ndt = 1e-4\nhydrodynamic_radius = 0.8\n"
           "solid_zone_outside_membrane = false\nscheme = "
        << scheme
        << "\n[lattice]\nnx = 48\nny = 48\ndx = 4e-5\n"
           "[dem]\nbodies_x = 3\nbodies_y = 3\nradius = 1e-4\nspacing = 6e-4\norigin = 4e-4\n"
           "density = 2620\nthickness = 1e-3\nvx = 1e-3\nvy = -4e-4\n"
           "[lbm]\nrho0 = 2787\nviscosity = 1.7e-3\nthickness = 180e-6\nedge_west = periodic\n"
           "edge_east = periodic\nedge_south = periodic\nedge_north = periodic\n"
           "[lbm:run]\noutput_every = 1000\n";
    std::string cmd = (mush::test::bin_dir() / "mush-couple").string() + " " +
                      (dir / "case.ini").string() + " --out=" + (dir / "run").string() + " > " +
                      (dir / "out.txt").string() + " 2>&1";
    int st = std::system(cmd.c_str());
    INFO(mush::test::slurp(dir / "out.txt"));
    REQUIRE(WIFEXITED(st));
    REQUIRE(WEXITSTATUS(st) == 0);

    // Grains: the peer's closing momentum. Initially 9 disks at (vx, vy), the liquid at rest.
    nlohmann::json dem = nlohmann::json::parse(std::ifstream(dir / "run" / "dem" / "summary.json"));
    const double m = 2620 * M_PI * 1e-8 * 1e-3;
    const double p0x = 9 * m * 1e-3, p0y = 9 * m * -4e-4;
    // Liquid: the last field file, sum of rho u over the nodes times the node volume.
    fs::path last;
    for (auto& e : fs::directory_iterator(dir / "run" / "lbm"))
        if (e.path().filename().string().rfind("fields_", 0) == 0 &&
            e.path().filename() > last.filename())
            last = e.path();
    REQUIRE(!last.empty());
    auto f = mush::h5::open_file(last);
    auto rho = mush::h5::read<double>(f, "density");
    auto u = mush::h5::read<double>(f, "velocity");
    double lx = 0, ly = 0;
    for (size_t k = 0; k < rho.size(); ++k) {
        lx += rho[k] * u[2 * k];
        ly += rho[k] * u[2 * k + 1];
    }
    lx *= dx * dx * thickness;
    ly *= dx * dx * thickness;
    const double gx = dem["momentum_x"].get<double>(), gy = dem["momentum_y"].get<double>();
    const double p0 = std::hypot(p0x, p0y);
    // The liquid's force on the grains of the last step (coupling.dat's last row), held for the
    // next DEM step in the parallel scheme.
    double px = 0, py = 0;
    if (scheme == "parallel") {
        std::ifstream series(dir / "run" / "coupling.dat");
        std::string line, last_row;
        while (std::getline(series, line))
            if (!line.empty() && line[0] != '#')
                last_row = line;
        std::istringstream row(last_row);
        double step = 0, time = 0, frac = 0;
        REQUIRE(row >> step >> time >> frac >> px >> py);
        REQUIRE(step == 1000);
        px *= dt;
        py *= dt;
    }
    INFO("grains " << gx << " " << gy << ", liquid " << lx << " " << ly << ", pending " << px << " "
                   << py << ", initial " << p0x << " " << p0y);
    // The liquid must have taken a real share (the test is not vacuous) ...
    CHECK(std::hypot(lx, ly) > 1e-3 * p0);
    // ... and given it back exactly.
    CHECK(std::fabs(gx + lx + px - p0x) / p0 < 1e-10);
    CHECK(std::fabs(gy + ly + py - p0y) / p0 < 1e-10);
}
} // namespace

TEST_CASE("coupled.momentum: grains plus liquid conserve momentum over 1000 coupling steps") {
    check_momentum("serial");
}

TEST_CASE("coupled.momentum: the parallel scheme conserves it too, the last step's forces "
          "pending") {
    check_momentum("parallel");
}
