// Writes the malformed-input corpus (tests/corpus/{ini,exchange,snapshot,lbm,tiff}): each file is
// a valid input of mush's own writers, then broken one way (wrong units, negative sizes, NaN,
// huge dimensions, truncation, wrong schema version, wrong types and shapes, damaged bytes).
// Run by tests/corpus/make_corpus.sh; the files are checked in, so the replay test
// (tests/faults, faults.corpus.*) needs neither this program nor a generator at test time.
//
//   mush-make-corpus OUT_DIR [GOOD_DIR]
// GOOD_DIR receives the unbroken file of each kind (tests/fuzz/base: the bases the edit fuzzers
// start from).
#include "common/h5io.hpp"
#include "exchange/message.hpp"
#include "exchange/schema.hpp"
#include "generate/sample.hpp"
#include "io/snapshot.hpp"
#include "lbm/solver.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <hdf5.h>
#include <limits>
#include <random>
#include <string>
#include <vector>

namespace fs = std::filesystem;
namespace h5 = mush::h5;
using mush::exchange::Message;

namespace {

const double nan_value = std::numeric_limits<double>::quiet_NaN();
int written = 0;
fs::path good_dir; // where the unbroken files go (the edit fuzzers' bases), if given

void keep_good(const std::string& name, const std::string& bytes) {
    if (good_dir.empty())
        return;
    fs::create_directories(good_dir);
    std::ofstream(good_dir / name, std::ios::binary) << bytes;
}

void write_bytes(const fs::path& p, const std::string& bytes) {
    fs::create_directories(p.parent_path());
    std::ofstream(p, std::ios::binary) << bytes;
    ++written;
}

std::string read_bytes(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

// ---- INI: one file per (executable, fault); the executable is the file name's prefix.
void ini_corpus(const fs::path& dir) {
    struct Case {
        const char* exe;
        const char* name;
        std::string text;
    };
    std::vector<Case> cases = {
        // mush-dem
        {"mush-dem", "wrong_unit_dt", "[dem]\ndt = 1e-7 s\n"},
        {"mush-dem", "wrong_unit_scale", "[sample]\nscale = 50 %\n"},
        {"mush-dem", "negative_scale", "[sample]\nscale = -1\n"},
        {"mush-dem", "nan_scale", "[sample]\nscale = nan\n"},
        {"mush-dem", "inf_dt", "[dem]\ndt = inf\n"},
        {"mush-dem", "huge_measurement_circles",
         "[sample]\nmeasurement_circles = 99999999999999999999999\n"},
        {"mush-dem", "unknown_key", "[sample]\nno_such_key = 1\n"},
        {"mush-dem", "unknown_section", "[nowhere]\nscale = 1\n"},
        {"mush-dem", "bad_preset", "[sample]\npreset = Z\n"},
        {"mush-dem", "missing_equals", "[sample]\nscale 0.5\n"},
        {"mush-dem", "unterminated_section", "[sample\nscale = 0.5\n"},
        {"mush-dem", "key_outside_section", "scale = 0.5\n"},
        {"mush-dem", "empty_value", "[sample]\nscale =\n"},
        {"mush-dem", "hex_garbage", "[sample]\nscale = 0x\n"},
        {"mush-dem", "trailing_garbage", "[sample]\nscale = 0.5abc\n"},
        {"mush-dem", "bad_mode", "[run]\nmode = explode\n"},
        {"mush-dem", "missing_input", "[run]\nmode = shear\ninput = /nonexistent/sample.h5\n"},
        // mush-lbm
        {"mush-lbm", "negative_nx", "[lbm]\nnx = -5\n"},
        {"mush-lbm", "zero_dx", "[lbm]\ndx = 0\n"},
        {"mush-lbm", "nan_dt", "[lbm]\ndt = nan\n"},
        {"mush-lbm", "wrong_unit_dx", "[lbm]\ndx = 40 um\n"},
        {"mush-lbm", "huge_nx", "[lbm]\nnx = 1e12\n"},
        {"mush-lbm", "overflow_ny", "[lbm]\nny = 18446744073709551617\n"},
        {"mush-lbm", "tau_below_half", "[lbm]\ndt = 1e-14\n"},
        {"mush-lbm", "negative_steps", "[run]\nsteps = -10\n"},
        {"mush-lbm", "bad_case", "[run]\ncase = volcano\n"},
        {"mush-lbm", "restart_missing", "[run]\nrestart = /nonexistent/checkpoint.h5\nsteps = 1\n"},
        {"mush-lbm", "unknown_key", "[lbm]\nfoo = 1\n"},
        {"mush-lbm", "fraction_exponent", "[lbm]\nnx = 1.5\n"},
        {"mush-lbm", "minus_inf", "[lbm]\ndx = -inf\n"},
        // mush-couple
        {"mush-couple", "negative_steps", "[coupling]\nsteps = -1\n"},
        {"mush-couple", "zero_dt", "[coupling]\ndt = 0\n"},
        {"mush-couple", "nan_timeout", "[coupling]\ntimeout_s = nan\n"},
        {"mush-couple", "huge_capacity", "[coupling]\ncapacity_mib = 99999999\n"},
        {"mush-couple", "huge_lattice", "[lattice]\nnx = 100000000\nny = 100000000\n"},
        {"mush-couple", "wrong_unit_dx", "[lattice]\ndx = 4e-5 m\n"},
        {"mush-couple", "missing_component",
         "[components]\ndem = /nonexistent/mush-dem\n[coupling]\nsteps = 1\n"},
        {"mush-couple", "bad_flag", "[coupling]\nsolid_zone_outside_membrane = maybe\n"},
        {"mush-couple", "unknown_section", "[plasma]\ntemperature = 3\n"},
        {"mush-couple", "hydrodynamic_radius_above_one", "[coupling]\nhydrodynamic_radius = 1.5\n"},
        {"mush-couple", "bad_dem_key", "[dem]\nno_such_dem_key = 1\n[coupling]\nsteps = 1\n"},
    };
    // Damaged text, for each executable.
    for (const char* exe : {"mush-dem", "mush-lbm", "mush-couple"}) {
        cases.push_back({exe, "binary_garbage",
                         std::string("\x7f"
                                     "ELF\x02\x01\x01\0\0\0\x89"
                                     "PNG\r\n",
                                     16)});
        cases.push_back({exe, "nul_in_value",
                         std::string("[lbm]\nnx = 1\0"
                                     "00\n",
                                     15)});
        cases.push_back({exe, "long_line", "[x" + std::string(20000, 'y') + "]\nkey = 1\n"});
        cases.push_back({exe, "only_brackets", "[]\n=\n"});
        // Boost's error text substitutes %tokens% until none is left: this line hung (fuzz_ini).
        cases.push_back({exe, "percent_token_line", "[lbm]\nx%invalid_line%\n"});
        cases.push_back({exe, "utf8_key",
                         "[sample]\n\xc3\xa9"
                         "chelle = 1\n"});
    }
    for (const auto& c : cases)
        write_bytes(dir / "ini" / (std::string(c.exe) + "__" + c.name + ".ini"), c.text);
}

// ---- exchange buffers: a valid message of each kind, then one thing wrong.
Message dem_state_message(size_t n) {
    Message m(mush::exchange::dem_state());
    std::vector<int64_t> id(n), body(n);
    for (size_t i = 0; i < n; ++i)
        id[i] = body[i] = static_cast<int64_t>(i);
    std::vector<double> pos(2 * n);
    for (size_t i = 0; i < n; ++i) {
        pos[2 * i] = 3e-4 + 4e-4 * static_cast<double>(i);
        pos[2 * i + 1] = 5e-4;
    }
    m.step = 3;
    m.time_s = 3e-4;
    m.put("bodies/id", id, {n});
    m.put("bodies/position", pos, {n, 2});
    m.put("bodies/angle", std::vector<double>(n, 0.0), {n});
    m.put("bodies/velocity", std::vector<double>(2 * n, 1e-3), {n, 2});
    m.put("bodies/angular_velocity", std::vector<double>(n, 0.0), {n});
    m.put("bodies/mass", std::vector<double>(n, 1e-7), {n});
    m.put("bodies/inertia", std::vector<double>(n, 1e-15), {n});
    m.put("circles/body", body, {n});
    m.put("circles/offset", std::vector<double>(2 * n, 0.0), {n, 2});
    m.put("circles/radius", std::vector<double>(n, 1e-4), {n});
    m.put("walls/endpoints", std::vector<double>{0, 0, 1e-3, 0}, {1, 4});
    m.put("walls/velocity", std::vector<double>{0, 0}, {1, 2});
    m.put("membrane/body", std::vector<int64_t>(), {0});
    return m;
}

Message lbm_output_message(size_t nx, size_t ny) {
    Message m(mush::exchange::lbm_output());
    m.step = 3;
    m.put("hydro_force", std::vector<double>(2 * nx * ny, 1e-9), {ny, nx, 2});
    m.put("pressure", std::vector<double>(nx * ny, 0.5), {ny, nx});
    return m;
}

Message lbm_input_message(size_t nx, size_t ny) {
    Message m(mush::exchange::lbm_input());
    m.step = 3;
    m.put("solid_fraction", std::vector<double>(nx * ny, 0.25), {ny, nx});
    m.put("solid_velocity", std::vector<double>(2 * nx * ny, 0.0), {ny, nx, 2});
    m.put("node_kind", std::vector<uint8_t>(nx * ny, 0), {ny, nx});
    return m;
}

Message dem_input_message(size_t n) {
    Message m(mush::exchange::dem_input());
    m.step = 3;
    m.put("body_force", std::vector<double>(2 * n, 1e-9), {n, 2});
    m.put("body_torque", std::vector<double>(n, 0.0), {n});
    return m;
}

std::string image_of(const Message& m) {
    auto img = m.encode();
    return std::string(reinterpret_cast<const char*>(img.data()), img.size());
}

// Applies `edit` to an HDF5 file copy of `image` and returns the edited file's bytes.
std::string edited(const std::string& image, const fs::path& scratch,
                   const std::function<void(hid_t)>& edit) {
    write_bytes(scratch, image);
    --written;
    hid_t f = H5Fopen(scratch.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    edit(f);
    H5Fclose(f);
    return read_bytes(scratch);
}

void drop(hid_t f, const char* path) {
    H5Ldelete(f, path, H5P_DEFAULT);
}

template <typename T>
void replace(hid_t f, const std::string& path, const std::vector<T>& data,
             const std::vector<hsize_t>& shape, const std::string& units = "1") {
    if (H5Lexists(f, path.c_str(), H5P_DEFAULT) > 0)
        H5Ldelete(f, path.c_str(), H5P_DEFAULT);
    auto slash = path.rfind('/');
    if (slash != std::string::npos && slash > 0) {
        h5::Handle g = h5::open_or_create_group(f, path.substr(0, slash));
        h5::write(g, path.substr(slash + 1), data, shape, units);
    } else {
        h5::write(f, path, data, shape, units);
    }
}

void set_attr(hid_t obj, const char* name, double v) {
    if (H5Aexists(obj, name) > 0)
        H5Adelete(obj, name);
    h5::attr(obj, name, v);
}
void set_attr(hid_t obj, const char* name, int64_t v) {
    if (H5Aexists(obj, name) > 0)
        H5Adelete(obj, name);
    h5::attr(obj, name, v);
}
void set_attr(hid_t obj, const char* name, const std::string& v) {
    if (H5Aexists(obj, name) > 0)
        H5Adelete(obj, name);
    h5::attr(obj, name, v);
}

// A dataset that claims `rows` x `cols` doubles but stores none (chunked, never written).
void huge_dataset(hid_t f, const std::string& path, hsize_t rows, hsize_t cols) {
    if (H5Lexists(f, path.c_str(), H5P_DEFAULT) > 0)
        H5Ldelete(f, path.c_str(), H5P_DEFAULT);
    hsize_t dims[2] = {rows, cols}, chunk[2] = {64, std::min<hsize_t>(cols, 64)};
    int rank = cols > 0 ? 2 : 1;
    if (rank == 1)
        dims[1] = chunk[1] = 0;
    hid_t space = H5Screate_simple(rank, dims, nullptr);
    hid_t dcpl = H5Pcreate(H5P_DATASET_CREATE);
    H5Pset_chunk(dcpl, rank, chunk);
    hid_t d = H5Dcreate2(f, path.c_str(), H5T_IEEE_F64LE, space, H5P_DEFAULT, dcpl, H5P_DEFAULT);
    h5::attr(d, "units", std::string("m"));
    H5Dclose(d);
    H5Pclose(dcpl);
    H5Sclose(space);
}

// Byte-level damage common to every binary kind.
void byte_damage(const fs::path& dir, const std::string& stem, const std::string& good,
                 const char* ext) {
    write_bytes(dir / (stem + "__empty" + ext), "");
    write_bytes(dir / (stem + "__truncated_8" + ext), good.substr(0, 8));
    write_bytes(dir / (stem + "__truncated_half" + ext), good.substr(0, good.size() / 2));
    write_bytes(dir / (stem + "__truncated_last_byte" + ext), good.substr(0, good.size() - 1));
    std::mt19937 rng(static_cast<unsigned>(good.size()));
    for (int k = 0; k < 3; ++k) {
        std::string bad = good;
        for (int i = 0; i < 16; ++i)
            bad[rng() % std::min<size_t>(bad.size(), 2048)] ^= static_cast<char>(1 + rng() % 255);
        write_bytes(dir / (stem + "__flipped_header_" + std::to_string(k) + ext), bad);
    }
    write_bytes(dir / (stem + "__text_not_hdf5" + ext), "this is not an HDF5 file\n");
}

void exchange_corpus(const fs::path& dir, const fs::path& scratch) {
    const fs::path out = dir / "exchange";
    const std::string st = image_of(dem_state_message(3));
    const std::string li = image_of(lbm_input_message(6, 4));
    const std::string lo = image_of(lbm_output_message(6, 4));
    const std::string di = image_of(dem_input_message(3));
    keep_good("dem_state.h5", st);
    keep_good("lbm_input.h5", li);
    keep_good("lbm_output.h5", lo);
    keep_good("dem_input.h5", di);
    // The file name says which message the reader expects: <message>__<fault>.h5.
    auto put = [&](const char* msg, const char* name, const std::string& bytes) {
        write_bytes(out / (std::string(msg) + "__" + name + ".h5"), bytes);
    };
    put("dem_state", "schema_version_99",
        edited(st, scratch, [](hid_t f) { set_attr(f, "schema_version", int64_t{99}); }));
    put("dem_state", "other_message_name",
        edited(st, scratch, [](hid_t f) { set_attr(f, "message", std::string("lbm_output")); }));
    put("dem_state", "missing_positions",
        edited(st, scratch, [](hid_t f) { drop(f, "bodies/position"); }));
    put("dem_state", "positions_in_mm", edited(st, scratch, [](hid_t f) {
            replace(f, "bodies/position", std::vector<double>(6, 0.5), {3, 2}, "mm");
        }));
    put("dem_state", "positions_wrong_rank", edited(st, scratch, [](hid_t f) {
            replace(f, "bodies/position", std::vector<double>(6, 0.5), {6}, "m");
        }));
    put("dem_state", "ids_as_float", edited(st, scratch, [](hid_t f) {
            replace(f, "bodies/id", std::vector<double>{0, 1, 2}, {3});
        }));
    put("dem_state", "lengths_disagree", edited(st, scratch, [](hid_t f) {
            replace(f, "bodies/mass", std::vector<double>(5, 1e-7), {5}, "kg");
        }));
    put("dem_state", "circle_body_out_of_range", edited(st, scratch, [](hid_t f) {
            replace(f, "circles/body", std::vector<int64_t>{0, 1, 77}, {3}, "-");
        }));
    put("dem_state", "negative_circle_body", edited(st, scratch, [](hid_t f) {
            replace(f, "circles/body", std::vector<int64_t>{0, -1, 2}, {3}, "-");
        }));
    put("dem_state", "nan_position", edited(st, scratch, [](hid_t f) {
            replace(f, "bodies/position", std::vector<double>{nan_value, 0, 1e-4, 1e-4, 2e-4, 2e-4},
                    {3, 2}, "m");
        }));
    put("dem_state", "negative_radius", edited(st, scratch, [](hid_t f) {
            replace(f, "circles/radius", std::vector<double>{1e-4, -1e-4, 1e-4}, {3}, "m");
        }));
    put("dem_state", "zero_radius", edited(st, scratch, [](hid_t f) {
            replace(f, "circles/radius", std::vector<double>{1e-4, 1e-4, 0.0}, {3}, "m");
        }));
    put("dem_state", "negative_mass", edited(st, scratch, [](hid_t f) {
            replace(f, "bodies/mass", std::vector<double>{1e-7, -1e-7, 1e-7}, {3}, "kg");
        }));
    put("dem_state", "zero_inertia", edited(st, scratch, [](hid_t f) {
            replace(f, "bodies/inertia", std::vector<double>{0.0, 1e-15, 1e-15}, {3}, "kg m^2");
        }));
    put("dem_state", "negative_membrane_body", edited(st, scratch, [](hid_t f) {
            replace(f, "membrane/body", std::vector<int64_t>{0, -2, 1}, {3}, "-");
        }));
    put("dem_state", "inf_wall_endpoint", edited(st, scratch, [](hid_t f) {
            replace(f, "walls/endpoints",
                    std::vector<double>{0, 0, std::numeric_limits<double>::infinity(), 0}, {1, 4},
                    "m");
        }));
    put("dem_state", "wall_endpoint_1e308", edited(st, scratch, [](hid_t f) {
            replace(f, "walls/endpoints", std::vector<double>{-1e308, 0, 1e308, 0}, {1, 4}, "m");
        }));
    put("dem_state", "position_2_km", edited(st, scratch, [](hid_t f) {
            replace(f, "bodies/position", std::vector<double>{2e3, 0, 1e-4, 1e-4, 2e-4, 2e-4},
                    {3, 2}, "m");
        }));
    put("dem_state", "huge_bodies", edited(st, scratch, [](hid_t f) {
            huge_dataset(f, "bodies/position", hsize_t(1) << 33, 2);
        }));
    put("dem_state", "membrane_out_of_range", edited(st, scratch, [](hid_t f) {
            replace(f, "membrane/body", std::vector<int64_t>{0, 1, 1000000}, {3}, "-");
        }));
    put("dem_state", "no_step", edited(st, scratch, [](hid_t f) {
            if (H5Aexists(f, "step") > 0)
                H5Adelete(f, "step");
            if (H5Lexists(f, "step", H5P_DEFAULT) > 0)
                H5Ldelete(f, "step", H5P_DEFAULT);
        }));
    put("lbm_input", "node_kind_200", edited(li, scratch, [](hid_t f) {
            replace(f, "node_kind", std::vector<uint8_t>(24, 200), {4, 6}, "-");
        }));
    put("lbm_input", "solid_fraction_1_5", edited(li, scratch, [](hid_t f) {
            replace(f, "solid_fraction", std::vector<double>(24, 1.5), {4, 6});
        }));
    put("lbm_input", "solid_fraction_negative", edited(li, scratch, [](hid_t f) {
            std::vector<double> v(24, 0.25);
            v[7] = -0.5;
            replace(f, "solid_fraction", v, {4, 6});
        }));
    put("lbm_input", "node_kind_5", edited(li, scratch, [](hid_t f) {
            std::vector<uint8_t> v(24, 0);
            v[23] = 5;
            replace(f, "node_kind", v, {4, 6}, "-");
        }));
    put("lbm_input", "solid_fraction_nan", edited(li, scratch, [](hid_t f) {
            replace(f, "solid_fraction", std::vector<double>(24, nan_value), {4, 6});
        }));
    put("lbm_input", "velocity_shape_mismatch", edited(li, scratch, [](hid_t f) {
            replace(f, "solid_velocity", std::vector<double>(2 * 20, 0.0), {4, 5, 2}, "m/s");
        }));
    put("lbm_input", "missing_node_kind",
        edited(li, scratch, [](hid_t f) { drop(f, "node_kind"); }));
    put("lbm_output", "force_in_dyn", edited(lo, scratch, [](hid_t f) {
            replace(f, "hydro_force", std::vector<double>(48, 1.0), {4, 6, 2}, "dyn");
        }));
    put("lbm_output", "pressure_as_int", edited(lo, scratch, [](hid_t f) {
            replace(f, "pressure", std::vector<int64_t>(24, 1), {4, 6}, "Pa");
        }));
    put("lbm_output", "huge_pressure", edited(lo, scratch, [](hid_t f) {
            huge_dataset(f, "pressure", hsize_t(1) << 20, hsize_t(1) << 20);
        }));
    put("dem_input", "missing_torque",
        edited(di, scratch, [](hid_t f) { drop(f, "body_torque"); }));
    put("dem_input", "force_rank_3", edited(di, scratch, [](hid_t f) {
            replace(f, "body_force", std::vector<double>(6, 0.0), {3, 1, 2}, "N");
        }));
    put("dem_input", "bad_command",
        edited(di, scratch, [](hid_t f) { set_attr(f, "command", std::string("self_destruct")); }));
    byte_damage(out, "dem_state", st, ".h5");
    byte_damage(out, "lbm_output", lo, ".h5");
}

// ---- DEM snapshots: a small generated sample, then one thing wrong.
void snapshot_corpus(const fs::path& dir, const fs::path& scratch) {
    mush::dem::SampleSpec spec;
    spec.scale = 0.06;
    spec.measurement_circles = 0;
    mush::dem::GenerationReport rep;
    auto sim = mush::dem::generate_sample(spec, rep);
    if (sim.walls().empty()) {
        double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
        for (const auto& p : sim.bodies().position) {
            x0 = std::min(x0, p.x()), y0 = std::min(y0, p.y());
            x1 = std::max(x1, p.x()), y1 = std::max(y1, p.y());
        }
        const double e = 1e-3;
        auto wall = [&](const char* name, double ax, double ay, double bx, double by, double nx,
                        double ny) {
            mush::dem::Wall w;
            w.name = name;
            w.a = {ax, ay};
            w.b = {bx, by};
            w.inward_normal = {nx, ny};
            return w;
        };
        sim.add_wall(wall("left", x0 - e, y0 - e, x0 - e, y1 + e, 1, 0));
        sim.add_wall(wall("right", x1 + e, y0 - e, x1 + e, y1 + e, -1, 0));
        sim.add_wall(wall("bottom", x0 - e, y0 - e, x1 + e, y0 - e, 0, 1));
        auto top = wall("top", x0 - e, y1 + e, x1 + e, y1 + e, 0, -1);
        top.mode = mush::dem::WallMode::Servo;
        top.target_stress = 1e-3;
        top.span_wall_a = 0;
        top.span_wall_b = 1;
        sim.add_wall(top);
    }
    if (sim.bonds().empty()) {
        const auto& cb = sim.bodies().circle_begin;
        sim.add_bond(cb[0], cb[1]); // a circle of body 0 and one of body 1
    }
    const fs::path base = scratch.parent_path() / "snapshot_base.h5";
    mush::dem::io::write_snapshot(sim, base);
    const std::string good = read_bytes(base);
    keep_good("snapshot.h5", good);
    const size_t n = sim.bodies().size(), m = sim.circles().radius.size();
    const fs::path out = dir / "snapshot";
    auto put = [&](const char* name, const std::function<void(hid_t)>& edit) {
        write_bytes(out / (std::string("snapshot__") + name + ".h5"), edited(good, scratch, edit));
    };
    put("missing_bodies_group", [](hid_t f) { drop(f, "bodies"); });
    put("missing_parameters", [](hid_t f) { drop(f, "parameters"); });
    put("missing_radius", [](hid_t f) { drop(f, "circles/radius"); });
    put("nan_position", [&](hid_t f) {
        std::vector<double> p(2 * n, 1e-3);
        p[2] = nan_value;
        replace(f, "bodies/position", p, {n, 2}, "m");
    });
    put("inf_velocity", [&](hid_t f) {
        std::vector<double> v(2 * n, 0.0);
        v[0] = std::numeric_limits<double>::infinity();
        replace(f, "bodies/velocity", v, {n, 2}, "m/s");
    });
    put("negative_radius",
        [&](hid_t f) { replace(f, "circles/radius", std::vector<double>(m, -1e-4), {m}, "m"); });
    put("zero_mass",
        [&](hid_t f) { replace(f, "bodies/mass", std::vector<double>(n, 0.0), {n}, "kg"); });
    put("negative_inertia", [&](hid_t f) {
        replace(f, "bodies/inertia", std::vector<double>(n, -1.0), {n}, "kg m^2");
    });
    put("circle_begin_decreasing", [&](hid_t f) {
        std::vector<int64_t> cb(n + 1);
        for (size_t i = 0; i <= n; ++i)
            cb[i] = static_cast<int64_t>(i == n ? m : (n - i) % (m + 1));
        replace(f, "bodies/circle_begin", cb, {n + 1});
    });
    put("circle_begin_past_end", [&](hid_t f) {
        std::vector<int64_t> cb(n + 1, 0);
        for (size_t i = 0; i <= n; ++i)
            cb[i] = static_cast<int64_t>(i * 1000);
        cb[n] = static_cast<int64_t>(m);
        replace(f, "bodies/circle_begin", cb, {n + 1});
    });
    put("circle_body_out_of_range", [&](hid_t f) {
        replace(f, "circles/body", std::vector<int64_t>(m, static_cast<int64_t>(n + 5)), {m});
    });
    put("membrane_out_of_range", [&](hid_t f) {
        replace(f, "membrane/body", std::vector<int64_t>{0, 1, static_cast<int64_t>(n * 10)}, {3});
    });
    put("contact_pair_out_of_range", [&](hid_t f) {
        replace(f, "history/pair", std::vector<int64_t>{0, static_cast<int64_t>(m + 100)}, {1, 2});
        replace(f, "history/residual_overlap", std::vector<double>{0.0}, {1}, "m");
        replace(f, "history/shear_force", std::vector<double>{0.0}, {1}, "N");
        replace(f, "history/rolling_moment", std::vector<double>{0.0}, {1}, "N m");
    });
    put("wall_span_out_of_range", [&](hid_t f) {
        hsize_t w = 0;
        {
            std::vector<hsize_t> shape;
            auto e = h5::read<double>(f, "walls/endpoints", &shape, 2);
            w = shape[0];
        }
        replace(f, "walls/span_walls", std::vector<int64_t>(2 * w, 99), {w, 2});
    });
    put("wall_span_negative", [&](hid_t f) {
        const auto w = static_cast<hsize_t>(sim.walls().size());
        replace(f, "walls/span_walls", std::vector<int64_t>(2 * w, -7), {w, 2});
    });
    put("wall_mode_7", [&](hid_t f) {
        const auto w = static_cast<hsize_t>(sim.walls().size());
        replace(f, "walls/mode", std::vector<int64_t>(w, 7), {w});
    });
    put("wall_normal_zero", [&](hid_t f) {
        const auto w = static_cast<hsize_t>(sim.walls().size());
        replace(f, "walls/inward_normal", std::vector<double>(2 * w, 0.0), {w, 2});
    });
    put("wall_nan_endpoint", [&](hid_t f) {
        const auto w = static_cast<hsize_t>(sim.walls().size());
        std::vector<double> e(4 * w, 1e-3);
        e[5] = nan_value;
        replace(f, "walls/endpoints", e, {w, 4}, "m");
    });
    put("wall_endpoints_3_columns", [&](hid_t f) {
        const auto w = static_cast<hsize_t>(sim.walls().size());
        replace(f, "walls/endpoints", std::vector<double>(4 * w, 1e-3), {4 * w / 3, 3}, "m");
    });
    put("wall_velocity_short", [](hid_t f) {
        replace(f, "walls/velocity", std::vector<double>(2, 0.0), {1, 2}, "m/s");
    });
    put("wall_servo_gain_negative", [&](hid_t f) {
        const auto w = static_cast<hsize_t>(sim.walls().size());
        replace(f, "walls/servo_gain", std::vector<double>(w, -0.5), {w});
    });
    put("wall_contact_names_wall_99", [&](hid_t f) {
        replace(f, "history/wall_pair", std::vector<int64_t>{0, 99}, {1, 2});
        replace(f, "history/wall_shear_force", std::vector<double>{0.0}, {1}, "N");
        replace(f, "history/wall_rolling_moment", std::vector<double>{0.0}, {1}, "N m");
    });
    put("history_lengths_disagree", [&](hid_t f) {
        replace(f, "history/pair", std::vector<int64_t>{0, 1}, {1, 2});
        replace(f, "history/residual_overlap", std::vector<double>(40, 0.0), {40}, "m");
        replace(f, "history/shear_force", std::vector<double>(40, 0.0), {40}, "N");
        replace(f, "history/rolling_moment", std::vector<double>(40, 0.0), {40}, "N m");
    });
    put("bond_circle_out_of_range", [&](hid_t f) {
        const auto nb = static_cast<hsize_t>(sim.bonds().size());
        std::vector<int64_t> b(nb, 0);
        b[0] = static_cast<int64_t>(m) + 1000;
        replace(f, "bonds/circle_b", b, {nb});
    });
    put("bond_arrays_disagree", [&](hid_t f) {
        const auto nb = static_cast<hsize_t>(sim.bonds().size());
        replace(f, "bonds/normal_force", std::vector<double>(nb + 50, 0.0), {nb + 50}, "N");
    });
    put("bond_nan_moment", [&](hid_t f) {
        const auto nb = static_cast<hsize_t>(sim.bonds().size());
        replace(f, "bonds/moment", std::vector<double>(nb, nan_value), {nb}, "N m");
    });
    put("external_force_nan", [&](hid_t f) {
        std::vector<double> v(2 * n, 0.0);
        v[1] = nan_value;
        replace(f, "bodies/external_force", v, {n, 2}, "N");
    });
    put("positions_one_column", [&](hid_t f) {
        replace(f, "bodies/position", std::vector<double>(2 * n, 1e-3), {2 * n, 1}, "m");
    });
    put("negative_kn_elastic", [](hid_t f) {
        h5::Handle g(H5Gopen2(f, "parameters", H5P_DEFAULT));
        set_attr(g, "contact.kn_elastic", -4e-3);
    });
    put("inf_friction", [](hid_t f) {
        h5::Handle g(H5Gopen2(f, "parameters", H5P_DEFAULT));
        set_attr(g, "contact.friction", std::numeric_limits<double>::infinity());
    });
    put("position_1e308", [&](hid_t f) {
        std::vector<double> p(2 * n, 1e-3);
        p[0] = -1e308;
        p[2] = 1e308;
        replace(f, "bodies/position", p, {n, 2}, "m");
    });
    put("step_int64_max",
        [](hid_t f) { set_attr(f, "step", std::numeric_limits<int64_t>::max()); });
    put("sparse_800_m", [&](hid_t f) { // grains 1e-4 m wide, 800 m apart (fuzz_snapshot_edits)
        std::vector<double> p(2 * n, 1e-3);
        p[0] = -400.0;
        p[2] = 400.0;
        replace(f, "bodies/position", p, {n, 2}, "m");
        std::vector<hsize_t> shape;
        auto c = h5::read<double>(f, "circles/position", &shape, 2);
        c[0] = -400.0;
        c[2] = 400.0;
        replace(f, "circles/position", c, shape, "m");
    });
    put("negative_dt", [](hid_t f) {
        h5::Handle g(H5Gopen2(f, "parameters", H5P_DEFAULT));
        set_attr(g, "dt", -1e-7);
    });
    put("nan_dt", [](hid_t f) {
        h5::Handle g(H5Gopen2(f, "parameters", H5P_DEFAULT));
        set_attr(g, "dt", nan_value);
    });
    put("nan_time", [](hid_t f) { set_attr(f, "time", nan_value); });
    put("thickness_zero", [](hid_t f) {
        h5::Handle g(H5Gopen2(f, "parameters", H5P_DEFAULT));
        set_attr(g, "thickness", 0.0);
    });
    put("positions_wrong_rank", [&](hid_t f) {
        replace(f, "bodies/position", std::vector<double>(2 * n, 0.0), {2 * n}, "m");
    });
    put("group_code_9",
        [&](hid_t f) { replace(f, "bodies/group", std::vector<uint8_t>(n, 9), {n}); });
    put("huge_circles", [](hid_t f) { huge_dataset(f, "circles/offset", hsize_t(1) << 32, 2); });
    put("positions_as_int", [&](hid_t f) {
        replace(f, "bodies/position", std::vector<int64_t>(2 * n, 1), {n, 2}, "m");
    });
    put("zero_bodies", [](hid_t f) { replace(f, "bodies/id", std::vector<int64_t>(), {0}); });
    byte_damage(out, "snapshot", good, ".h5");
}

// ---- LBM checkpoints: an 8 x 6 lattice, then one thing wrong.
void lbm_corpus(const fs::path& dir, const fs::path& scratch) {
    mush::lbm::SolverParameters p;
    p.nx = 8;
    p.ny = 6;
    mush::lbm::Solver s(p);
    for (int k = 0; k < 3; ++k)
        s.step();
    const fs::path base = scratch.parent_path() / "lbm_base.h5";
    s.write_checkpoint(base);
    const std::string good = read_bytes(base);
    keep_good("checkpoint.h5", good);
    const size_t nodes = 48;
    const fs::path out = dir / "lbm";
    auto put = [&](const char* name, const std::function<void(hid_t)>& edit) {
        write_bytes(out / (std::string("checkpoint__") + name + ".h5"),
                    edited(good, scratch, edit));
    };
    put("format_99", [](hid_t f) { set_attr(f, "format", std::string("mush.lbm.checkpoint.99")); });
    put("other_program", [](hid_t f) { set_attr(f, "format", std::string("palabos.checkpoint")); });
    put("nx_mismatch", [](hid_t f) { set_attr(f, "nx", int64_t{9}); });
    put("negative_ny", [](hid_t f) { set_attr(f, "ny", int64_t{-6}); });
    put("tau_mismatch", [](hid_t f) { set_attr(f, "tau", 0.51); });
    put("nan_tau", [](hid_t f) { set_attr(f, "tau", nan_value); });
    put("missing_populations", [](hid_t f) { drop(f, "populations"); });
    put("population_short", [](hid_t f) {
        replace(f, "populations/h4", std::vector<double>(10, 0.0), {2, 5});
    });
    put("population_nan", [](hid_t f) {
        std::vector<hsize_t> shape;
        auto v = h5::read<double>(f, "populations/h0", &shape, 2);
        v.assign(v.size(), nan_value);
        replace(f, "populations/h0", v, shape);
    });
    put("node_kind_short", [](hid_t f) {
        replace(f, "node_kind", std::vector<uint8_t>(5, 0), {1, 5});
    });
    put("node_kind_200", [&](hid_t f) {
        replace(f, "node_kind", std::vector<uint8_t>(nodes, 200), {6, 8});
    });
    put("solid_fraction_short", [](hid_t f) {
        replace(f, "solid_fraction", std::vector<double>(3, 0.0), {1, 3});
    });
    put("solid_fraction_nan", [&](hid_t f) {
        replace(f, "solid_fraction", std::vector<double>(nodes, nan_value), {6, 8});
    });
    put("solid_fraction_2", [&](hid_t f) {
        replace(f, "solid_fraction", std::vector<double>(nodes, 2.0), {6, 8});
    });
    put("solid_velocity_short", [](hid_t f) {
        replace(f, "solid_velocity", std::vector<double>(4, 0.0), {1, 2, 2}, "m/s");
    });
    put("population_transposed", [](hid_t f) {
        std::vector<hsize_t> shape;
        auto v = h5::read<double>(f, "populations/h2", &shape, 2);
        replace(f, "populations/h2", v, {shape[1], shape[0]});
    });
    put("population_inf", [](hid_t f) {
        std::vector<hsize_t> shape;
        auto v = h5::read<double>(f, "populations/h3", &shape, 2);
        v[v.size() / 2] = std::numeric_limits<double>::infinity();
        replace(f, "populations/h3", v, shape);
    });
    put("solid_velocity_nan", [&](hid_t f) {
        replace(f, "solid_velocity", std::vector<double>(2 * nodes, nan_value), {6, 8, 2}, "m/s");
    });
    put("body_acceleration_nan", [](hid_t f) { set_attr(f, "body_acceleration_x", nan_value); });
    put("step_int64_max",
        [](hid_t f) { set_attr(f, "step", std::numeric_limits<int64_t>::max()); });
    put("missing_step", [](hid_t f) { H5Adelete(f, "step"); });
    put("negative_step", [](hid_t f) { set_attr(f, "step", int64_t{-5}); });
    put("huge_population", [](hid_t f) { huge_dataset(f, "populations/h1", hsize_t(1) << 31, 4); });
    byte_damage(out, "checkpoint", good, ".h5");
}

// ---- TIFF: a hand-built little-endian greyscale file, then one thing wrong.
struct TiffSpec {
    uint32_t width = 4, height = 3;
    uint16_t bits = 16, samples = 1, compression = 1, format = 1, photometric = 1;
    int64_t strip_offset = -1; // -1: right after the header
    uint32_t strip_bytes = 0;  // 0: width * height * bits / 8
    uint32_t next_ifd = 0;
    bool big_endian = false;
    std::string magic = "II*";
};

std::string tiff_bytes(const TiffSpec& s) {
    std::string out;
    auto u16 = [&](uint16_t v) { out += char(v & 0xff), out += char(v >> 8); };
    auto u32 = [&](uint32_t v) {
        for (int i = 0; i < 4; ++i)
            out += char((v >> (8 * i)) & 0xff);
    };
    const uint32_t pixels_bytes = s.width * s.height * s.bits / 8 * s.samples;
    out += s.magic.substr(0, 2);
    u16(42);
    u32(8); // first IFD
    struct Entry {
        uint16_t tag, type;
        uint32_t count, value;
    };
    const uint32_t n_entries = 9;
    const uint32_t data_offset = 8 + 2 + n_entries * 12 + 4;
    std::vector<Entry> e = {
        {256, 4, 1, s.width},
        {257, 4, 1, s.height},
        {258, 3, 1, s.bits},
        {259, 3, 1, s.compression},
        {262, 3, 1, s.photometric},
        {273, 4, 1, s.strip_offset < 0 ? data_offset : static_cast<uint32_t>(s.strip_offset)},
        {277, 3, 1, s.samples},
        {279, 4, 1, s.strip_bytes ? s.strip_bytes : pixels_bytes},
        {339, 3, 1, s.format},
    };
    u16(static_cast<uint16_t>(e.size()));
    for (const auto& x : e) {
        u16(x.tag);
        u16(x.type);
        u32(x.count);
        if (x.type == 3)
            u16(static_cast<uint16_t>(x.value)), u16(0);
        else
            u32(x.value);
    }
    u32(s.next_ifd);
    for (uint32_t i = 0; i < std::min<uint32_t>(pixels_bytes, 4096u); ++i)
        out += char(i * 7);
    return out;
}

void tiff_corpus(const fs::path& dir) {
    const fs::path out = dir / "tiff";
    auto put = [&](const char* name, const std::string& bytes) {
        write_bytes(out / (std::string("image__") + name + ".tif"), bytes);
    };
    TiffSpec ok;
    put("zero_width", tiff_bytes([&] {
            TiffSpec s = ok;
            s.width = 0;
            return s;
        }()));
    put("zero_height", tiff_bytes([&] {
            TiffSpec s = ok;
            s.height = 0;
            return s;
        }()));
    put("huge_dimensions", tiff_bytes([&] {
            TiffSpec s = ok;
            s.width = 1u << 20;
            s.height = 1u << 20;
            s.strip_bytes = 24;
            return s;
        }()));
    put("huge_width_one_row", tiff_bytes([&] {
            TiffSpec s = ok;
            s.width = 0xffffffffu;
            s.height = 1;
            s.strip_bytes = 24;
            return s;
        }()));
    put("bits_12", tiff_bytes([&] {
            TiffSpec s = ok;
            s.bits = 12;
            return s;
        }()));
    put("bits_64_float", tiff_bytes([&] {
            TiffSpec s = ok;
            s.bits = 64;
            s.format = 3;
            return s;
        }()));
    put("rgb_three_samples", tiff_bytes([&] {
            TiffSpec s = ok;
            s.samples = 3;
            s.photometric = 2;
            return s;
        }()));
    put("unknown_compression", tiff_bytes([&] {
            TiffSpec s = ok;
            s.compression = 60000;
            return s;
        }()));
    put("jpeg_compression_garbage", tiff_bytes([&] {
            TiffSpec s = ok;
            s.compression = 7;
            return s;
        }()));
    put("strip_past_end", tiff_bytes([&] {
            TiffSpec s = ok;
            s.strip_offset = 1 << 30;
            return s;
        }()));
    put("next_ifd_past_end", tiff_bytes([&] {
            TiffSpec s = ok;
            s.next_ifd = 0x7fffffff;
            return s;
        }()));
    put("signed_int_format", tiff_bytes([&] {
            TiffSpec s = ok;
            s.format = 2;
            return s;
        }()));
    put("bad_magic", tiff_bytes([&] {
            TiffSpec s = ok;
            s.magic = "XX*";
            return s;
        }()));
    // Not in the corpus, since libtiff repairs or tolerates them and the first page reads
    // correctly: a palette image without a colour map (read as greyscale), strip byte counts
    // too small for the pixels (recomputed), a directory chain that loops (stopped).
    put("not_a_tiff_png", std::string("\x89PNG\r\n\x1a\n\0\0\0\rIHDR", 16));
    const std::string good = tiff_bytes(ok);
    write_bytes(out / "image__truncated_header.tif", good.substr(0, 6));
    write_bytes(out / "image__truncated_ifd.tif", good.substr(0, 40));
    write_bytes(out / "image__truncated_pixels.tif", good.substr(0, good.size() - 5));
    write_bytes(out / "image__empty.tif", "");
}

} // namespace

int main(int argc, char** argv) {
    if (argc != 2 && argc != 3) {
        std::fprintf(stderr, "usage: mush-make-corpus OUT_DIR [GOOD_DIR]\n");
        return 2;
    }
    if (argc == 3)
        good_dir = argv[2];
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
    const fs::path dir = argv[1];
    const fs::path scratch = fs::temp_directory_path() / "mush-corpus-scratch" / "edit.h5";
    fs::create_directories(scratch.parent_path());
    ini_corpus(dir);
    exchange_corpus(dir, scratch);
    snapshot_corpus(dir, scratch);
    lbm_corpus(dir, scratch);
    tiff_corpus(dir);
    fs::remove_all(scratch.parent_path());
    std::printf("wrote %d corpus files under %s\n", written, dir.c_str());
    return 0;
}
