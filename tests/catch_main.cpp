// The main of every Catch2 test executable. Tests write their scratch files (run folders,
// recordings, reports) under std::filesystem::temp_directory_path(); here each test process gets
// a folder of its own there, through TMPDIR, which the mush executables it starts inherit. A
// passing run removes it; a failing one keeps it and says where (so does MUSH_KEEP_TEST_FILES=1),
// so that repeated test runs do not fill /tmp and a failure's files can be read afterwards.
#define CATCH_CONFIG_RUNNER
#include <catch2/catch.hpp>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <unistd.h>

int main(int argc, char* argv[]) {
    namespace fs = std::filesystem;
    std::error_code ec;
    const std::string exe = argc > 0 ? fs::path(argv[0]).filename().string() : "test";
    const fs::path mine =
        fs::temp_directory_path(ec) / ("mush-test-" + exe + "-" + std::to_string(::getpid()));
    const bool scratch = !ec && fs::create_directories(mine, ec) && !ec;
    if (scratch)
        ::setenv("TMPDIR", mine.c_str(), 1);
    const int rc = Catch::Session().run(argc, argv);
    if (scratch) {
        if (rc == 0 && !std::getenv("MUSH_KEEP_TEST_FILES"))
            fs::remove_all(mine, ec);
        else
            std::fprintf(stderr, "%s: test files kept in %s\n", exe.c_str(), mine.c_str());
    }
    return rc;
}
