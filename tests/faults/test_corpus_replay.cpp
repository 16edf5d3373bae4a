// Replays the malformed-input corpus (tests/corpus) through the real executables and readers:
//   ini/<exe>__<fault>.ini      -> <exe> FILE --out=DIR          (mush-dem, mush-lbm, mush-couple)
//   snapshot/*.h5               -> mush-dem --run.mode=shear --run.input=FILE, and the reader
//   lbm/*.h5                    -> mush-lbm --run.restart=FILE, and the reader
//   exchange/<message>__*.h5    -> the exchange-buffer reader (+ the coupler's mapping)
//   tiff/*.tif                  -> the TIFF reader of mush-analyze
// (the readers through mush-corpus-check). Every input must be refused: a clear message
// ("error:" or "failed:" with the program name), a non-zero exit, no signal, no sanitizer report,
// within 20 s.
#include "test_support.hpp"

#include <catch2/catch.hpp>
#include <chrono>
#include <csignal>
#include <fcntl.h>
#include <filesystem>
#include <map>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>

namespace fs = std::filesystem;

namespace {

using Outcome = mush::test::RunResult;

// Under the sanitizer build (debug preset), LeakSanitizer reports the small blocks libhdf5 1.10
// itself leaks while it refuses some damaged files (~56 bytes, its own mallocs); they are
// suppressed (tests/fuzz/lsan.supp), any other leak is not.
Outcome run(const std::vector<std::string>& args, const fs::path& log, double limit_s = 20) {
    static const std::string lsan = "suppressions=" + std::string(MUSH_SOURCE_DIR_FOR_TESTS) +
                                    "/tests/fuzz/lsan.supp:print_suppressions=0";
    return mush::test::run_logged(args, log, limit_s, {{"LSAN_OPTIONS", lsan}});
}

fs::path corpus_dir() {
    return fs::path(MUSH_SOURCE_DIR_FOR_TESTS) / "tests" / "corpus";
}

// Inputs whose refusal must name the very field that is wrong (not only some other problem the
// edit caused, such as a unit attribute): the value-range checks of the exchange schema and of
// the snapshot and checkpoint readers.
const char* field_named(const std::string& what) {
    static const std::pair<const char*, const char*> table[] = {
        {"exchange/dem_state__negative_radius.h5", "'circles/radius' element 1 is -0.0001 m"},
        {"exchange/dem_state__zero_radius.h5", "'circles/radius'"},
        {"exchange/dem_state__negative_mass.h5", "'bodies/mass'"},
        {"exchange/dem_state__zero_inertia.h5", "'bodies/inertia'"},
        {"exchange/dem_state__circle_body_out_of_range.h5", "'circles/body' element 2 is 77"},
        {"exchange/dem_state__negative_circle_body.h5", "'circles/body' element 1 is -1"},
        {"exchange/dem_state__membrane_out_of_range.h5", "'membrane/body'"},
        {"exchange/dem_state__negative_membrane_body.h5", "'membrane/body'"},
        {"exchange/lbm_input__node_kind_200.h5", "'node_kind' element 0 is 200"},
        {"exchange/lbm_input__node_kind_5.h5", "'node_kind' element 23 is 5"},
        {"exchange/lbm_input__solid_fraction_1_5.h5", "'solid_fraction'"},
        {"exchange/lbm_input__solid_fraction_negative.h5", "'solid_fraction' element 7"},
        {"snapshot/snapshot__wall_span_out_of_range.h5", "'walls/span_walls' element 0 is 99"},
        {"snapshot/snapshot__wall_span_negative.h5", "'walls/span_walls'"},
        {"snapshot/snapshot__wall_mode_7.h5", "'walls/mode'"},
        {"snapshot/snapshot__wall_normal_zero.h5", "'walls/inward_normal'"},
        {"snapshot/snapshot__wall_velocity_short.h5", "'walls/velocity'"},
        {"snapshot/snapshot__bond_circle_out_of_range.h5", "'bonds/circle_b'"},
        {"snapshot/snapshot__bond_arrays_disagree.h5", "'bonds/normal_force'"},
        {"snapshot/snapshot__history_lengths_disagree.h5", "'history/pair'"},
        {"snapshot/snapshot__external_force_nan.h5", "'bodies/external_force'"},
        {"snapshot/snapshot__negative_kn_elastic.h5", "'contact.kn_elastic'"},
        {"exchange/dem_state__wall_endpoint_1e308.h5", "'walls/endpoints' element 0 is -1e+308 m"},
        {"exchange/dem_state__position_2_km.h5", "'bodies/position' element 0 is 2000 m"},
        {"snapshot/snapshot__position_1e308.h5", "'bodies/position' row 0"},
        {"snapshot/snapshot__step_int64_max.h5", "step 9223372036854775807"},
        {"snapshot/snapshot__sparse_800_m.h5", "contact-search cells"},
        {"lbm/checkpoint__step_int64_max.h5", "step 9223372036854775807"},
        {"__percent_token_line.ini", "the line 'x%invalid_line%'"},
        {"lbm/checkpoint__population_nan.h5", "'populations/h0'"},
        {"lbm/checkpoint__population_transposed.h5", "'populations/h2'"},
        {"lbm/checkpoint__solid_velocity_nan.h5", "'solid_velocity'"},
    };
    for (const auto& [file, field] : table)
        if (what.find(file) != std::string::npos)
            return field;
    return nullptr;
}

// What every refusal must look like.
void check_refused(const Outcome& o, const std::string& what, std::map<std::string, int>& exits) {
    INFO(what << "\n" << o.output);
    CHECK_FALSE(o.timed_out);
    CHECK(WIFEXITED(o.status)); // not killed by a signal (a crash, an abort, a sanitizer)
    CHECK(o.output.find("runtime error") == std::string::npos); // UBSan
    CHECK(o.output.find("AddressSanitizer") == std::string::npos);
    if (WIFEXITED(o.status)) {
        CHECK(WEXITSTATUS(o.status) != 0);
        CHECK(WEXITSTATUS(o.status) != 127); // the executable ran
        ++exits[std::to_string(WEXITSTATUS(o.status))];
    }
    CHECK((o.output.find("error: ") != std::string::npos ||
           o.output.find("failed: ") != std::string::npos));
    if (const char* field = field_named(what))
        CHECK(o.output.find(field) != std::string::npos);
    CHECK(o.output.find("runtime error") == std::string::npos); // UBSan
    CHECK(o.output.find("AddressSanitizer") == std::string::npos);
    CHECK(o.output.find("LeakSanitizer") == std::string::npos);
}

std::vector<fs::path> files_in(const std::string& kind) {
    std::vector<fs::path> out;
    for (auto& e : fs::directory_iterator(corpus_dir() / kind))
        if (e.is_regular_file())
            out.push_back(e.path());
    std::sort(out.begin(), out.end());
    return out;
}

} // namespace

TEST_CASE("every malformed input of the corpus is refused clearly by the real executables") {
    const fs::path bin = mush::test::bin_dir();
    const fs::path tmp = fs::temp_directory_path() / ("mush-corpus-" + std::to_string(getpid()));
    fs::remove_all(tmp);
    fs::create_directories(tmp);
    std::map<std::string, int> exits;
    size_t inputs = 0, runs = 0;
    for (const auto& f : files_in("ini")) {
        const std::string exe = f.stem().string().substr(0, f.stem().string().find("__"));
        Outcome o = run({(bin / exe).string(), f.string(), "--out=" + (tmp / "run").string()},
                        tmp / "log.txt");
        check_refused(o, exe + " " + f.string(), exits);
        ++inputs;
        ++runs;
    }
    for (const std::string kind : {"exchange", "snapshot", "lbm", "tiff"})
        for (const auto& f : files_in(kind)) {
            Outcome o =
                run({(bin / "mush-corpus-check").string(), kind, f.string()}, tmp / "log.txt");
            check_refused(o, "reader (" + kind + ") " + f.string(), exits);
            ++inputs;
            ++runs;
            if (kind == "snapshot") {
                Outcome d = run({(bin / "mush-dem").string(), "--run.mode=shear",
                                 "--run.input=" + f.string(), "--out=" + (tmp / "dem").string()},
                                tmp / "log.txt");
                check_refused(d, "mush-dem --run.input=" + f.string(), exits);
                ++runs;
            }
            if (kind == "lbm") {
                Outcome d =
                    run({(bin / "mush-lbm").string(), "--run.restart=" + f.string(), "--lbm.nx=8",
                         "--lbm.ny=6", "--run.steps=2", "--out=" + (tmp / "lbm").string()},
                        tmp / "log.txt");
                check_refused(d, "mush-lbm --run.restart=" + f.string(), exits);
                ++runs;
            }
        }
    CHECK(inputs >= 100);
    std::string tally;
    for (const auto& [code, n] : exits)
        tally += " exit " + code + ": " + std::to_string(n) + ";";
    WARN(inputs << " corpus inputs, " << runs << " runs;" << tally);
    fs::remove_all(tmp);
}
