#include "common/error.hpp"
#include "common/ini_text.hpp"

#include <catch2/catch.hpp>

TEST_CASE("one value out of an INI text: sections, comments, last occurrence wins") {
    const std::string text = "# effective options\n"
                             "[coupling]\n"
                             "dt = 6.66e-4  # s\n"
                             "n_sub = 100 ; per coupling step\n"
                             "[lbm]\n"
                             "  thickness=180e-6\n"
                             "[coupling]\n"
                             "n_sub = 10\n";
    CHECK(mush::ini_lookup(text, "coupling", "dt") == std::optional<std::string>("6.66e-4"));
    CHECK(mush::ini_number(text, "coupling", "n_sub", 0) == 10);
    CHECK(mush::ini_number(text, "lbm", "thickness", 0) == 180e-6);
    CHECK(mush::ini_number(text, "lbm", "dt", 1.5) == 1.5); // another section's key
    CHECK_FALSE(mush::ini_lookup(text, "dem", "thickness"));
    CHECK_FALSE(mush::ini_lookup_file("/nonexistent/config.ini", "dem", "thickness"));
}

TEST_CASE("a value that is not a number is refused naming section, key and value") {
    CHECK_THROWS_WITH(mush::ini_number("[lbm]\nviscosity = 1.7e-3 Pa s\n", "lbm", "viscosity", 0),
                      Catch::Contains("[lbm] viscosity") && Catch::Contains("not a number"));
}
