// Paper analysis on DEM states written by the test (tiny, hand-built): the Love-Weber stress of
// a known contact, the plate stress of a grain pressed by the plate, and a whole synthetic run
// directory (sample + snapshots + LBM fields + coupler.ini) through analyse_run, the report and
// paper-compare, against numbers known by construction.
#include "common/error.hpp"
#include "common/h5io.hpp"
#include "common/run_directory.hpp"
#include "exchange/node_kind.hpp"
#include "io/snapshot.hpp"
#include "measure/measurement_circle.hpp"
#include "paper/dem_state.hpp"
#include "paper/liquid_field.hpp"
#include "paper/paper_analysis.hpp"
#include "paper/paper_compare.hpp"
#include "paper/paper_report.hpp"
#include "walls/push_plate.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <fstream>
#include <numbers>
#include <unistd.h>

using namespace mush;
using namespace mush::analysis::paper;
namespace fs = std::filesystem;

namespace {

fs::path fresh_dir(const std::string& name) {
    const fs::path d =
        fs::temp_directory_path() / ("mush_test_paper_" + name + "_" + std::to_string(::getpid()));
    fs::remove_all(d);
    fs::create_directories(d);
    return d;
}

dem::Parameters linear_params() {
    dem::Parameters p;
    p.contact.plastic = false; // F = k_n,e * overlap
    p.contact.kn_elastic = 4e-3;
    p.contact.kn_wall = 6e-3;
    p.contact.rolling = 0;
    p.contact.wall_rolling = 0;
    p.dt = 1e-12; // the one step the reader takes moves nothing measurable
    return p;
}

} // namespace

TEST_CASE("Love-Weber stress of two pressed grains read back from a snapshot") {
    const fs::path dir = fresh_dir("lw");
    dem::Simulation sim(linear_params());
    const double r = 50e-6, overlap = 1e-6;
    const double a = r - overlap / 2; // centre to contact point
    sim.add_body({{{-a, 0}, r}}, 2620);
    sim.add_body({{{a, 0}, r}}, 2620);
    dem::io::write_snapshot(sim, dir / "two.h5");
    const DemState st = load_dem_state(dir / "two.h5");
    const auto contacts = st.sim->contacts();
    REQUIRE(contacts.size() == 1);
    const double F = 4e-3 * overlap;
    CHECK(contacts[0].force_on_j.norm() == Approx(F).epsilon(1e-9));
    // sigma = -(1/A) sum_b (x_c - x_b) (x) f_b: both bodies give -a F in xx.
    const double R = 10 * r;
    const dem::Measurer m(*st.sim);
    const auto res = m.measure({0, 0}, R);
    const double sxx = 2 * a * F / (std::numbers::pi * R * R);
    CHECK(res.bodies_inside == 2);
    CHECK(res.stress(0, 0) == Approx(sxx).epsilon(1e-6));
    CHECK(std::abs(res.stress(1, 1)) < 1e-9 * sxx);
    CHECK(res.p_mean == Approx(sxx / 2).epsilon(1e-6));
    CHECK(res.q_half == Approx(sxx / 2).epsilon(1e-6));
    CHECK(res.q_full == Approx(sxx).epsilon(1e-6));
    // Packing: two disks minus their lens, over pi R^2.
    const double lens = 2 * r * r * std::acos(a / r) - 2 * a * std::sqrt(r * r - a * a);
    CHECK(res.packing_fraction ==
          Approx((2 * std::numbers::pi * r * r - lens) / (std::numbers::pi * R * R)).epsilon(1e-9));
    fs::remove_all(dir);
}

TEST_CASE("push-plate stress: normal force of a pressed grain over the plate length") {
    const fs::path dir = fresh_dir("plate");
    dem::Simulation sim(linear_params());
    const double r = 50e-6, overlap = 2e-6;
    sim.add_body({{{0, r - overlap}, r}}, 2620);
    dem::Wall w;
    w.a = {-200e-6, 0};
    w.b = {200e-6, 0};
    w.inward_normal = {0, 1};
    w.velocity = {0, 30e-6};
    sim.add_wall(w);
    dem::io::write_snapshot(sim, dir / "plate.h5");
    const DemState st = load_dem_state(dir / "plate.h5");
    REQUIRE(st.plate.found);
    CHECK(st.plate.speed_m_s == Approx(30e-6));
    CHECK(st.plate.x_right - st.plate.x_left == Approx(400e-6));
    CHECK(plate_normal_stress(*st.sim, st.plate) == Approx(6e-3 * overlap / 400e-6).epsilon(1e-6));
    // The DEM's own definition (walls/push_plate.hpp) agrees.
    CHECK(dem::plate_stress(*st.sim, st.plate.index) ==
          Approx(plate_normal_stress(*st.sim, st.plate)).epsilon(1e-9));
    fs::remove_all(dir);
}

namespace {

// A ring of membrane grains around a square lattice of grains, centred at (c, c).
dem::Simulation ring_sample(double r, int n_side, double c) {
    dem::Simulation sim(linear_params());
    const double pitch = 2 * r * 1.05; // not touching: no forces in the interior
    std::vector<int32_t> ring;
    const double half = 0.5 * pitch * (n_side - 1);
    for (int i = 0; i < n_side; ++i)
        for (int j = 0; j < n_side; ++j) {
            const double x = c - half + i * pitch, y = c - half + j * pitch;
            const bool edge = i == 0 || j == 0 || i == n_side - 1 || j == n_side - 1;
            sim.add_body({{{x, y}, r}}, 2620,
                         edge ? dem::BodyGroup::Membrane : dem::BodyGroup::Grain);
        }
    // Counter-clockwise around the square: bottom row, right column, top row, left column.
    auto idx = [&](int i, int j) { return int32_t(i * n_side + j); };
    for (int i = 0; i < n_side - 1; ++i)
        ring.push_back(idx(i, 0));
    for (int j = 0; j < n_side - 1; ++j)
        ring.push_back(idx(n_side - 1, j));
    for (int i = n_side - 1; i > 0; --i)
        ring.push_back(idx(i, n_side - 1));
    for (int j = n_side - 1; j > 0; --j)
        ring.push_back(idx(0, j));
    sim.set_membrane(ring);
    return sim;
}

void scale_about(dem::Simulation& sim, double s, double c) {
    auto B = sim.bodies();
    auto C = sim.circles();
    for (auto& p : B.position)
        p = dem::Vec2(c, c) + s * (p - dem::Vec2(c, c));
    for (size_t k = 0; k < C.size(); ++k)
        C.position[k] = B.position[size_t(C.body[k])];
    sim.set_state(B, C);
}

void write_field(const fs::path& path, long step, double time, size_t nx, size_t ny, double dx,
                 double ox, double oy, const std::vector<dem::Vec2>& poly_unused, double dp_in,
                 double cx, double cy, double half_side) {
    (void)poly_unused;
    std::vector<double> dp(nx * ny), vel(2 * nx * ny, 0);
    std::vector<uint8_t> kind(nx * ny);
    for (size_t j = 0; j < ny; ++j)
        for (size_t i = 0; i < nx; ++i) {
            const double x = ox + (i + 0.5) * dx, y = oy + (j + 0.5) * dx;
            const bool in = std::abs(x - cx) < half_side && std::abs(y - cy) < half_side;
            dp[j * nx + i] = in ? dp_in : 777;
            kind[j * nx + i] =
                uint8_t(in ? exchange::NodeKind::Liquid : exchange::NodeKind::SolidZone);
            vel[2 * (j * nx + i)] = 6e-5; // twice the plate speed everywhere
        }
    h5::Handle f = h5::create_file(path);
    h5::write(f, "pressure_change", dp, {ny, nx}, "Pa");
    h5::write(f, "velocity", vel, {ny, nx, 2}, "m/s");
    h5::write(f, "node_kind", kind, {ny, nx}, "1");
    h5::attr(f, "dx", dx);
    h5::attr(f, "time", time);
    h5::attr(f, "step", int64_t(step));
}

} // namespace

TEST_CASE("a synthetic coupled run through mush-analyze paper and paper-compare") {
    const fs::path run = fresh_dir("run");
    fs::create_directories(run / "dem");
    fs::create_directories(run / "lbm");
    const double r = 50e-6, c = 1e-3, d = 2 * r;
    const int n_side = 8;
    dem::Simulation s0 = ring_sample(r, n_side, c);
    dem::io::write_snapshot(s0, run / "dem" / "sample.h5");
    // Two states: the membrane contracted by s1, s2 about the centre, the plate raised by u.
    const double y0 = [&] {
        double y = 1e9;
        for (size_t k = 0; k < s0.circles().size(); ++k)
            y = std::min(y, s0.circles().position[k].y() - r);
        return y;
    }();
    const double pitch = 2 * r * 1.05, half = 0.5 * pitch * (n_side - 1);
    const std::vector<double> scales{0.99, 0.98}, us{0.2 * d, 0.4 * d}, times{1.0, 2.0};
    for (size_t k = 0; k < 2; ++k) {
        dem::Simulation s = ring_sample(r, n_side, c);
        scale_about(s, scales[k], c);
        dem::Wall w;
        w.a = {c - 2 * pitch, y0 + us[k]};
        w.b = {c + 2 * pitch, y0 + us[k]};
        w.inward_normal = {0, 1};
        w.velocity = {0, 30e-6};
        s.add_wall(w);
        s.restore(times[k], long(k + 1) * 100, {}, {});
        dem::io::write_snapshot(s, run / "dem" /
                                       ("snapshot_00000" + std::to_string((k + 1) * 100) + ".h5"));
        // The LBM field at the same time: dp = 10 k + 10 Pa inside a square well inside the
        // membrane, solid zone (excluded) outside it.
        write_field(run / "lbm" / ("fields_0000" + std::to_string(k + 1) + ".h5"), long(k + 1),
                    times[k], 60, 60, 40e-6, -2e-4, -2e-4, {}, 10.0 * (k + 1), c, c,
                    0.8 * half * scales[k]);
    }
    {
        std::ofstream ts(run / "dem" / "timeseries.csv");
        ts << "step,time_s,plate_displacement_m,plate_displacement_d,plate_stress_N_per_m\n";
        ts << "0,0,0,0,0\n100,1," << us[0] << "," << us[0] / d << ",1e-4\n200,2," << us[1] << ","
           << us[1] / d << ",3e-4\n";
        std::ofstream sj(run / "dem" / "summary.json");
        sj << R"({"figures": {"grains": 36, "mean_diameter_m": )" << d
           << R"(, "F0_N": 1.5e-8, "void_ratio": 0.15, "packing_fraction_measurement_circles": 0.87}})";
        std::ofstream ci(run / "coupler.ini");
        ci << "[lattice]\nnx = 60\norigin_x = -2e-4  # m\norigin_y = -2e-4\n[coupling]\nsteps = "
              "2\n";
    }
    const auto in = discover_run(run);
    REQUIRE(in.has_liquid());
    CHECK(in.snapshots.size() == 2);
    CHECK(in.lattice_origin_x == Approx(-2e-4));
    PaperSettings set;
    set.circle_diameter_d = 6; // the tiny sample
    set.gap_d = 0.5;
    set.map_at_d = {0.2};
    const auto res = analyse_run(in, set);
    REQUIRE(res.dem.size() == 3);
    CHECK(res.grains == 36);
    CHECK(res.plate_y_start_m == Approx(y0).epsilon(1e-12));
    CHECK(res.dem[0].eps_vol == 0);
    // Eq. 12: the membrane polygon scales by s (the plate stays below the ring: no penetration).
    CHECK(res.dem[1].area.penetration == 0);
    CHECK(res.dem[1].eps_vol == Approx(2 * std::log(0.99)).epsilon(1e-9));
    CHECK(res.dem[2].eps_vol == Approx(2 * std::log(0.98)).epsilon(1e-9));
    CHECK(res.dem[2].u_over_d == Approx(0.4).epsilon(1e-9));
    // Circles: the black one on the plate's middle, 0.5 d above the (moving) front.
    CHECK(res.dem[2].black.cx == Approx(c).epsilon(1e-12));
    CHECK(res.dem[2].black.cy == Approx(y0 + 0.4 * d + 0.5 * d + 3 * d).epsilon(1e-9));
    CHECK(res.dem[2].blue.cx == Approx(c + 2 * pitch).epsilon(1e-12));
    // Eq. 13: inside the membrane only the well's liquid nodes count.
    REQUIRE(res.liquid.size() == 2);
    CHECK(res.liquid[0].mean_dp_Pa == Approx(10.0).epsilon(1e-12));
    CHECK(res.liquid[1].mean_dp_Pa == Approx(20.0).epsilon(1e-12));
    CHECK(res.liquid[1].u_over_d == Approx(0.4).epsilon(1e-9));
    // The report: files and headline figures.
    RunDirectory rd(run / "analysis");
    const auto fig = write_paper_report(res, rd, nlohmann::json::object(), wall_seconds());
    CHECK(fig["eps_vol_final"].get<double>() == Approx(2 * std::log(0.98)).epsilon(1e-9));
    CHECK(fig["mean_dp_final_Pa"].get<double>() == Approx(20.0));
    CHECK(fig["peak_plate_stress"].get<double>() == Approx(3e-4));
    CHECK(fig["peak_plate_stress_at_d"].get<double>() == Approx(0.4));
    CHECK(fig["peak_plate_stress_beyond_1d"].is_null()); // u_y never reached 1 d
    CHECK(fig["grains"].get<int>() == 36);
    CHECK(fig["e0"].get<double>() == Approx(0.15));
    CHECK(fig.contains("q_convention"));
    for (const char* f : {"summary.json", "dem_series.dat", "plate_stress.dat", "liquid_series.dat",
                          "paper_fields.h5", "liquid_maps.xmf", "grain_maps.xmf"})
        CHECK(fs::exists(run / "analysis" / f));
    // paper-compare of the run with itself: table and CSL line.
    RunDirectory cd(run / "compare");
    const auto a = load_analysed_run(run, "A");
    const auto b = load_analysed_run(run / "analysis", "B");
    compare_runs({a, b}, cd);
    CHECK(fs::exists(run / "compare" / "compare.md"));
    std::ifstream md(run / "compare" / "compare.md");
    const std::string text((std::istreambuf_iterator<char>(md)), std::istreambuf_iterator<char>());
    CHECK(text.find("| A |") != std::string::npos);
    {
        // q in the runs' convention (the deviator by default), the paper's M = 0.428 of it.
        std::ifstream gp(run / "compare" / "compare_fig13ef_q_p.gp");
        const std::string g((std::istreambuf_iterator<char>(gp)), std::istreambuf_iterator<char>());
        CHECK(g.find("u 12:14") != std::string::npos);
        CHECK(g.find("u 20:22") != std::string::npos);
        CHECK(g.find("x*0.428") != std::string::npos);
        CHECK(g.find("u 12:13") == std::string::npos);
    }
    CHECK_THROWS(load_analysed_run(run / "dem", "X"));
    // The `mush run` stage layout: the shear run names its sample in dem/config.ini [run] input
    // and the generation's figures sit beside that sample.
    fs::create_directories(run / "generate");
    fs::rename(run / "dem" / "sample.h5", run / "generate" / "sample.h5");
    fs::rename(run / "dem" / "summary.json", run / "generate" / "summary.json");
    {
        std::ofstream cfg(run / "dem" / "config.ini");
        cfg << "[run]\nmode = shear\ninput = " << (run / "generate" / "sample.h5").string()
            << "  # path\n";
        std::ofstream sj(run / "dem" / "summary.json");
        sj << R"({"figures": {"grains": 64, "mean_diameter_m": )" << d << "}}";
    }
    const auto staged = discover_run(run);
    CHECK(staged.sample == run / "generate" / "sample.h5");
    CHECK(staged.dem_figures["F0_N"].get<double>() == Approx(1.5e-8));
    CHECK(staged.dem_figures["grains"].get<int>() == 36); // the generation's count wins
    const auto res2 = analyse_run(staged, set);
    CHECK(res2.dem[2].eps_vol == Approx(2 * std::log(0.98)).epsilon(1e-9));
    RunDirectory rd2(run / "analysis2"); // the maps re-read the sample where it is
    write_paper_report(res2, rd2, nlohmann::json::object(), wall_seconds());
    CHECK(fs::exists(run / "analysis2" / "grain_maps.xmf"));
    fs::remove_all(run);
}

TEST_CASE("a DEM-only run: liquid skipped and said so") {
    const fs::path run = fresh_dir("demonly");
    dem::Simulation s0 = ring_sample(50e-6, 6, 1e-3);
    dem::add_push_plate(s0, 0.3, 0.7, 30e-6);
    dem::io::write_snapshot(s0, run / "snapshot_000010.h5");
    const auto in = discover_run(run);
    CHECK_FALSE(in.has_liquid());
    PaperSettings set;
    set.mean_diameter_m = 100e-6;
    set.circle_diameter_d = 4;
    const auto res = analyse_run(in, set);
    CHECK(res.liquid.empty());
    bool said = false;
    for (const auto& n : res.notes)
        said |= n.find("DEM-only") != std::string::npos;
    CHECK(said);
    CHECK_THROWS_AS(discover_run(run / "nothing"), InputError);
    fs::remove_all(run);
}

TEST_CASE("paper-compare labels runs by the folder above their stage directory, and refuses a "
          "label twice") {
    CHECK(run_labels({"runs/C/analyse", "runs/D/analysis/", "/x/y/E"}, {}) ==
          std::vector<std::string>{"C", "D", "E"});
    CHECK(run_labels({"a/analyse", "b/analyse"}, {"one run", "two"}) ==
          std::vector<std::string>{"one_run", "two"});
    // Two `mush run` directories of one name (the old label, "analyse", twice, made the second
    // run's data files overwrite the first's and every overlay draw the last run).
    CHECK_THROWS_WITH(run_labels({"s1/C/analyse", "s2/C/analyse"}, {}),
                      Catch::Contains("both labelled 'C'") && Catch::Contains("--names"));
    CHECK_THROWS_WITH(run_labels({"a", "b"}, {"x"}), Catch::Contains("1 labels for 2"));
}
