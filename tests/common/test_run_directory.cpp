#include "common/error.hpp"
#include "common/h5io.hpp"
#include "common/plot.hpp"
#include "common/run_directory.hpp"
#include "common/xdmf.hpp"

#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <unistd.h>

namespace fs = std::filesystem;

namespace {
fs::path fresh_dir(const std::string& tag) {
    fs::path d = fs::temp_directory_path() / ("mush-rd-" + tag + "-" + std::to_string(getpid()));
    fs::remove_all(d);
    return d;
}
std::string slurp(const fs::path& p) {
    std::ifstream in(p);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
}
} // namespace

TEST_CASE("atomic writes leave no temporary and replace the old file whole") {
    mush::RunDirectory rd(fresh_dir("atomic"));
    rd.write_text("a.txt", "first");
    rd.write_text("a.txt", "second");
    CHECK(slurp(rd.file("a.txt")) == "second");
    for (auto& e : fs::directory_iterator(rd.path()))
        CHECK(e.path().filename().string().find(".partial") == std::string::npos);
    mush::Summary s;
    s.program("test");
    s.set("answer", 42);
    s.write(rd);
    CHECK(slurp(rd.file("summary.json")).find("\"answer\": 42") != std::string::npos);
    fs::remove_all(rd.path());
}

TEST_CASE("a JSON file reads back what write_json wrote; a missing or cut one names the file") {
    mush::RunDirectory rd(fresh_dir("json"));
    rd.write_json("summary.json", {{"figures", {{"eps_vol_final", -0.049}}}});
    const nlohmann::json j = mush::read_json_file(rd.file("summary.json"));
    CHECK(j["figures"]["eps_vol_final"].get<double>() == -0.049);
    CHECK_THROWS_AS(mush::read_json_file(rd.file("absent.json")), mush::InputError);
    CHECK_THROWS_WITH(mush::read_json_file(rd.file("absent.json")),
                      Catch::Contains("absent.json") && Catch::Contains("missing"));
    rd.write_text("cut.json", "{\"figures\": {\"eps_vol_final\": -0.0");
    CHECK_THROWS_WITH(mush::read_json_file(rd.file("cut.json")),
                      Catch::Contains("cut.json") && Catch::Contains("not valid JSON"));
    fs::remove_all(rd.path());
}

TEST_CASE("an unwritable directory is a clear error and the old file survives") {
    if (geteuid() == 0) {
        // root ignores permission bits; use a path under a regular file instead
        fs::path d = fresh_dir("ro");
        fs::create_directories(d);
        std::ofstream(d / "plain") << "x";
        CHECK_THROWS_AS(mush::write_file_atomic(d / "plain" / "f.txt", "y"), mush::RuntimeFailure);
        CHECK(slurp(d / "plain") == "x");
        fs::remove_all(d);
    } else {
        fs::path d = fresh_dir("ro");
        fs::create_directories(d);
        mush::write_file_atomic(d / "f.txt", "old");
        fs::permissions(d, fs::perms::owner_read | fs::perms::owner_exec);
        CHECK_THROWS_AS(mush::write_file_atomic(d / "f.txt", "new"), mush::RuntimeFailure);
        CHECK(slurp(d / "f.txt") == "old");
        fs::permissions(d, fs::perms::owner_all);
        fs::remove_all(d);
    }
}

TEST_CASE("HDF5 datasets carry units and read back with shape checks") {
    fs::path d = fresh_dir("h5");
    fs::create_directories(d);
    {
        mush::AtomicFile af(d / "x.h5");
        auto f = mush::h5::create_file(af.temp_path());
        auto g = mush::h5::open_or_create_group(f, "fields/t0");
        std::vector<double> v = {1, 2, 3, 4, 5, 6};
        mush::h5::write(g, "velocity", v, {3, 2}, "m/s");
        f.reset();
        af.commit();
    }
    auto f = mush::h5::open_file(d / "x.h5");
    std::vector<hsize_t> shape;
    auto v = mush::h5::read<double>(f, "fields/t0/velocity", &shape, 2);
    CHECK(v.size() == 6);
    CHECK(shape == std::vector<hsize_t>{3, 2});
    mush::h5::Handle ds(H5Dopen2(f, "fields/t0/velocity", H5P_DEFAULT));
    CHECK(mush::h5::read_attr_string(ds, "units") == "m/s");
    CHECK_THROWS_AS(mush::h5::read<double>(f, "fields/t0/velocity", nullptr, 3), mush::InputError);
    CHECK_THROWS_AS(mush::h5::read<double>(f, "fields/none", nullptr), mush::InputError);
    CHECK_THROWS_AS(mush::h5::read<int64_t>(f, "fields/t0/velocity", nullptr), mush::InputError);

    mush::xdmf::Collection c("fluid");
    mush::xdmf::UniformGrid2D grid;
    grid.nx = 2;
    grid.ny = 3;
    grid.attributes.push_back({"velocity", "x.h5:/fields/t0/velocity", {3, 2}, false});
    c.add(grid);
    c.write(d / "x.xmf");
    CHECK(slurp(d / "x.xmf").find("2DCoRectMesh") != std::string::npos);
    fs::remove_all(d);
}

TEST_CASE("a log x axis within one decade gets a label on every tic, over decades 1, 2 and 5") {
    // gnuplot labels decades only: p' from 4.9e-5 to 8.2e-5 N/m got no label at all.
    const std::string one = mush::gnuplot_log_x_axis(4.9e-5, 8.2e-5);
    CHECK(one.find("set logscale x\n") == 0);
    for (const char* k : {"'5{/Symbol \\264}10^{-5}' 5.000e-05", "'6{/Symbol \\264}10^{-5}'",
                          "'7{/Symbol \\264}10^{-5}'", "'8{/Symbol \\264}10^{-5}' 8.000e-05"})
        CHECK(one.find(k) != std::string::npos);
    CHECK(one.find("'4{/Symbol") == std::string::npos); // 4e-5 lies below 4.9e-5 / 1.05
    CHECK(one.find("'9{/Symbol") == std::string::npos); // 9e-5 lies above 8.2e-5 x 1.05
    CHECK(one.find("set xrange [") != std::string::npos);
    const std::string two = mush::gnuplot_log_x_axis(1.5e-5, 2.4e-4);
    for (const char* k : {"'2{/Symbol \\264}10^{-5}'", "'5{/Symbol \\264}10^{-5}'",
                          "'1{/Symbol \\264}10^{-4}'", "'2{/Symbol \\264}10^{-4}'"})
        CHECK(two.find(k) != std::string::npos);
    CHECK(two.find("'3{/Symbol") == std::string::npos);
    // Nothing positive to plot: the log scale alone, no range gnuplot would refuse.
    CHECK(mush::gnuplot_log_x_axis(HUGE_VAL, 0) == "set logscale x\n");
    CHECK(mush::gnuplot_log_x_axis(0, 1e-4) == "set logscale x\n");
}
