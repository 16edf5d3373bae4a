// Disk full and read-only outputs: runs of the real mush-lbm and of mush-couple (with the test
// peers) write into a 256 KiB tmpfs until it is full, and into a tmpfs remounted read-only. Each
// must stop with a clear error naming the path and the system error, leave nothing half-written
// under a final name (every file there opens and parses; no temporary left), and leave earlier
// outputs byte for byte as they were.
//
// Needs mount(2) (root, or CAP_SYS_ADMIN): where that is refused the test says so and skips.
#include "common/h5io.hpp"
#include "test_support.hpp"

#include <catch2/catch.hpp>
#include <cerrno>
#include <cstring>
#include <fcntl.h>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sys/mount.h>
#include <sys/wait.h>
#include <unistd.h>

namespace fs = std::filesystem;

namespace {

struct Tmpfs {
    fs::path dir;
    bool mounted = false;
    std::string why_not;
    explicit Tmpfs(const std::string& name, const char* size = "size=256k") {
        dir = fs::temp_directory_path() / (name + "-" + std::to_string(getpid()));
        fs::create_directories(dir);
        if (::mount("tmpfs", dir.c_str(), "tmpfs", 0, size) == 0)
            mounted = true;
        else
            why_not = std::string("mount -t tmpfs -o ") + size + " " + dir.string() + ": " +
                      std::strerror(errno);
    }
    bool remount_read_only() {
        return ::mount("tmpfs", dir.c_str(), "tmpfs", MS_REMOUNT | MS_RDONLY, nullptr) == 0;
    }
    ~Tmpfs() {
        if (mounted)
            ::umount2(dir.c_str(), MNT_DETACH);
        std::error_code ec;
        fs::remove_all(dir, ec);
    }
};

using Result = mush::test::RunResult;

Result run(const std::vector<std::string>& args, const fs::path& log) {
    return mush::test::run_logged(args, log);
}

// Reads every dataset of an HDF5 file in full; returns how many, or -1 if one is unreadable
// (a file whose close failed opens, but its data do not read back).
herr_t read_dataset(hid_t obj, const char* name, const H5O_info_t* info, void* count) {
    if (info->type != H5O_TYPE_DATASET)
        return 0;
    mush::h5::Handle ds(H5Dopen2(obj, name, H5P_DEFAULT));
    mush::h5::Handle type(H5Dget_type(ds));
    mush::h5::Handle space(H5Dget_space(ds));
    const hssize_t n = H5Sget_simple_extent_npoints(space);
    if (!ds.valid() || !type.valid() || n < 0)
        return -1;
    std::vector<char> buf(static_cast<size_t>(n) * H5Tget_size(type) + 1);
    if (n > 0 && H5Dread(ds, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf.data()) < 0)
        return -1;
    ++*static_cast<int*>(count);
    return 0;
}

int read_every_dataset(const fs::path& file) {
    mush::h5::Handle f = mush::h5::open_file(file);
    int count = 0;
    if (H5Ovisit(f, H5_INDEX_NAME, H5_ITER_NATIVE, read_dataset, &count) < 0)
        return -1;
    return count;
}

// Every file under `dir` whose name is final: opens and reads back in full (HDF5) or parses
// (JSON); no temporaries.
void check_nothing_half_written(const fs::path& dir) {
    int h5 = 0;
    for (auto& e : fs::recursive_directory_iterator(dir)) {
        if (!e.is_regular_file())
            continue;
        const std::string name = e.path().filename().string();
        INFO(e.path().string());
        CHECK(name.find(".partial-") == std::string::npos);
        if (e.path().extension() == ".h5") {
            ++h5;
            CHECK_NOTHROW(mush::h5::open_file(e.path()));
            CHECK(read_every_dataset(e.path()) > 0);
        }
        if (e.path().extension() == ".json")
            CHECK_NOTHROW(nlohmann::json::parse(std::ifstream(e.path())));
    }
    CHECK(h5 > 0);
}

std::map<std::string, std::string> contents(const fs::path& dir) {
    std::map<std::string, std::string> out;
    for (auto& e : fs::recursive_directory_iterator(dir))
        if (e.is_regular_file())
            out[fs::relative(e.path(), dir).string()] = mush::test::slurp(e.path());
    return out;
}

std::vector<std::string> lbm_args(const fs::path& out, long steps) {
    return {(mush::test::bin_dir() / "mush-lbm").string(),
            "--lbm.nx=30",
            "--lbm.ny=15",
            "--run.steps=" + std::to_string(steps),
            "--run.output_every=20",
            "--out=" + out.string()};
}

} // namespace

TEST_CASE("a full disk stops mush-lbm with a clear error and no half-written file") {
    Tmpfs disk("mush-diskfull");
    if (!disk.mounted) {
        WARN("SKIPPED: cannot mount a small tmpfs (" << disk.why_not << ")");
        return;
    }
    const fs::path log =
        fs::temp_directory_path() / ("mush-diskfull-" + std::to_string(getpid()) + ".txt");
    // A first run that fits: its outputs are the "earlier outputs" that must stay untouched.
    Result first = run(lbm_args(disk.dir / "first", 20), log);
    INFO(first.output);
    REQUIRE(first.code == 0);
    const auto before = contents(disk.dir / "first");
    // A second run that writes far more than is left.
    Result r = run(lbm_args(disk.dir / "second", 2000), log);
    INFO(r.output);
    CHECK(r.code == 1);
    CHECK(r.output.find("mush-lbm: failed: ") != std::string::npos);
    CHECK(r.output.find("No space left on device") != std::string::npos);
    CHECK(r.output.find(disk.dir.string() + "/second") != std::string::npos); // names the path
    check_nothing_half_written(disk.dir / "second");
    CHECK(contents(disk.dir / "first") == before);
}

// The disk fills exactly while the last checkpoint is closed (HDF5 writes its metadata then):
// that close used to go unchecked, so a checkpoint.h5 whose data did not read back landed under
// its final name, the run failed later on series.gp, and HDF5's exit handler, closing the torn
// file again, ended the process with SIGSEGV.
TEST_CASE("a disk that fills while a file is being closed gives the error, not a crash") {
    Tmpfs disk("mush-diskfull-close");
    if (!disk.mounted) {
        WARN("SKIPPED: cannot mount a small tmpfs (" << disk.why_not << ")");
        return;
    }
    const fs::path log =
        fs::temp_directory_path() / ("mush-diskfull-close-" + std::to_string(getpid()) + ".txt");
    Result r =
        run({(mush::test::bin_dir() / "mush-lbm").string(), "--lbm.nx=60", "--lbm.ny=30",
             "--run.steps=20", "--run.output_every=20", "--out=" + (disk.dir / "x").string()},
            log);
    INFO(r.output);
    CHECK(r.code == 1); // not 139 (SIGSEGV)
    CHECK(r.output.find("mush-lbm: failed: cannot write '" + (disk.dir / "x").string()) !=
          std::string::npos);
    CHECK(r.output.find("No space left on device") != std::string::npos);
    check_nothing_half_written(disk.dir / "x");
}

TEST_CASE("a read-only output directory stops mush-lbm and mush-couple with a clear error") {
    Tmpfs disk("mush-readonly", "size=4m");
    if (!disk.mounted) {
        WARN("SKIPPED: cannot mount a small tmpfs (" << disk.why_not << ")");
        return;
    }
    const fs::path log =
        fs::temp_directory_path() / ("mush-readonly-" + std::to_string(getpid()) + ".txt");
    Result first = run(lbm_args(disk.dir / "lbm", 20), log);
    REQUIRE(first.code == 0);
    const auto before = contents(disk.dir / "lbm");
    REQUIRE(disk.remount_read_only());
    // The same run again into the same (now read-only) directory, and a fresh one beside it.
    for (const char* out : {"lbm", "fresh"}) {
        Result r = run(lbm_args(disk.dir / out, 20), log);
        INFO(r.output);
        CHECK(r.code != 0);
        CHECK(r.code < 128);
        CHECK(r.output.find("mush-lbm: ") != std::string::npos);
        CHECK(r.output.find("Read-only file system") != std::string::npos);
    }
    CHECK(contents(disk.dir / "lbm") == before);
    // The coupler: refuses at once, starts no component, leaves no segment.
    Result c = run({(mush::test::bin_dir() / "mush-couple").string(),
                    "--components.dem=" + (mush::test::bin_dir() / "peer-dem").string(),
                    "--components.lbm=" + (mush::test::bin_dir() / "peer-lbm").string(),
                    "--out=" + (disk.dir / "coupled").string()},
                   log);
    INFO(c.output);
    CHECK(c.code != 0);
    CHECK(c.code < 128);
    CHECK(c.output.find("mush-couple: ") != std::string::npos);
    CHECK(c.output.find("Read-only file system") != std::string::npos);
}
