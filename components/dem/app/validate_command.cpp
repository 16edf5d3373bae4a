#include "app/validate_command.hpp"

#include "validation/register.hpp"

#include <cstdio>
#include <string>
#include <vector>

namespace mush::dem::app {

int validate_command(int argc, char** argv) {
    std::vector<std::string> names;
    bool exact = false;
    for (int k = 0; k < argc; ++k) {
        const std::string a = argv[k];
        if (a == "--exact")
            exact = true;
        else
            names.push_back(a);
    }
    mush::validation::Registry reg;
    register_validation(reg);
    const auto out = mush::validation::run(reg, names, exact, true);
    std::fputs(mush::validation::table(out).c_str(), stdout);
    if (out.empty()) {
        std::fprintf(stderr, "mush-dem validate: no case matches\n");
        return 2;
    }
    for (const auto& o : out)
        if (!o.pass)
            return 1;
    return 0;
}

} // namespace mush::dem::app
