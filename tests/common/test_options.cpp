#include "common/error.hpp"
#include "common/options.hpp"

#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <unistd.h>

using mush::InputError;
using mush::Options;

namespace {
Options make() {
    Options o("mush-test", "test program");
    o.real("lbm.dx", 40e-6, "m", "lattice spacing", 0.0, 1.0, true)
        .integer("lbm.nx", 250, "1", "nodes along x", 2, 100000)
        .text("lbm.collision", "trt", "collision operator", {"bgk", "trt", "mrt"})
        .flag("dem.gravity", false, "gravity on");
    return o;
}
std::string write_ini(const std::string& text) {
    auto p =
        std::filesystem::temp_directory_path() / ("mush-opt-" + std::to_string(getpid()) + ".ini");
    std::ofstream(p) << text;
    return p.string();
}
} // namespace

TEST_CASE("defaults, file and command line, command line wins") {
    Options o = make();
    std::string f = write_ini("[lbm]\ndx = 2e-5  # m\nnx = 100\n[dem]\ngravity = true\n");
    o.parse_args({f, "--lbm.nx=64", "--lbm.collision", "bgk"});
    CHECK(o.get_real("lbm.dx") == Approx(2e-5));
    CHECK(o.get_integer("lbm.nx") == 64);
    CHECK(o.get_text("lbm.collision") == "bgk");
    CHECK(o.get_flag("dem.gravity"));
    CHECK(o.source("lbm.nx") == "command line");
    CHECK(o.source("lbm.dx") == "file " + f);
    auto j = o.to_json();
    CHECK(j["lbm.dx"]["unit"] == "m");
}

TEST_CASE("an option whose value is forgotten does not take the next option as its value") {
    Options o = make();
    CHECK_THROWS_WITH(o.parse_args({"--lbm.collision", "--lbm.nx=64"}),
                      Catch::Contains("option '--lbm.collision' needs a value; the next word, "
                                      "'--lbm.nx=64', is an option"));
    Options f = make(); // a flag before an option is the flag set
    f.parse_args({"--dem.gravity", "--lbm.nx=64"});
    CHECK(f.get_flag("dem.gravity"));
    CHECK(f.get_integer("lbm.nx") == 64);
    Options n = make(); // a negative number is a value
    CHECK_THROWS_WITH(n.parse_args({"--lbm.nx", "-3"}), Catch::Contains("lbm.nx"));
    CHECK(make().takes_value("lbm.nx"));
    CHECK(!make().takes_value("dem.gravity"));
    CHECK(!make().takes_value("no.such_key"));
}

TEST_CASE("unknown key in a file names the file and the key") {
    Options o = make();
    std::string f = write_ini("[lbm]\ndxx = 2e-5\n");
    try {
        o.parse_args({f});
        FAIL("no error");
    } catch (const InputError& e) {
        std::string m = e.what();
        CHECK(m.find(f) != std::string::npos);
        CHECK(m.find("lbm.dxx") != std::string::npos);
    }
}

TEST_CASE("bad values are refused with key, value, source and what is allowed") {
    Options o = make();
    auto msg = [&](std::vector<std::string> args) {
        try {
            o.parse_args(args);
        } catch (const InputError& e) {
            return std::string(e.what());
        }
        return std::string();
    };
    std::string m = msg({"--lbm.dx=-1"});
    CHECK(m.find("lbm.dx") != std::string::npos);
    CHECK(m.find("-1") != std::string::npos);
    CHECK(m.find("> 0") != std::string::npos);
    CHECK(m.find("command line") != std::string::npos);
    CHECK(msg({"--lbm.dx=nan"}).find("finite") != std::string::npos);
    CHECK(msg({"--lbm.nx=1"}).find("[2, 100000]") != std::string::npos);
    CHECK(msg({"--lbm.nx=3.5"}).find("integer") != std::string::npos);
    // a dimensionless key's unit "1" is not written after the number it would read as
    CHECK(msg({"--lbm.nx=abc"}).find("expected an integer") != std::string::npos);
    CHECK(msg({"--lbm.nx=abc"}).find("in 1") == std::string::npos);
    CHECK(msg({"--lbm.dx=abc"}).find("a number in m") != std::string::npos);
    CHECK(msg({"--lbm.dx=2"}).find("<= 1 m") != std::string::npos);
    CHECK(msg({"--lbm.collision=foo"}).find("bgk, trt, mrt") != std::string::npos);
    CHECK(msg({"--lbm.bogus=1"}).find("unknown option 'lbm.bogus'") != std::string::npos);
    CHECK(msg({"/nonexistent/file.ini"}).find("/nonexistent/file.ini") != std::string::npos);
}

TEST_CASE("help lists every key with unit and default") {
    Options o = make();
    std::string h = o.help();
    CHECK(h.find("--lbm.dx=4e-05") != std::string::npos);
    CHECK(h.find("[m]") != std::string::npos);
    CHECK(h.find("--dem.gravity=false") != std::string::npos);
    CHECK(o.to_ini().find("[lbm]") != std::string::npos);
}
