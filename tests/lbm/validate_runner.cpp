// Runs LBM validation cases by exact name and prints the table; exit 1 if any fails. Stands in
// for `mush validate NAME --exact` while the workflows driver does not exist.
#include "validation/register.hpp"

#include <cstdio>
#include <string>
#include <vector>

int main(int argc, char** argv) {
    mush::validation::Registry registry;
    mush::lbm::register_validation(registry);
    std::vector<std::string> names(argv + 1, argv + argc);
    const auto outcomes = mush::validation::run(registry, names, !names.empty(), true);
    std::printf("%s\n", mush::validation::table(outcomes).c_str());
    bool ok = !outcomes.empty();
    for (const auto& o : outcomes)
        ok = ok && o.pass;
    return ok ? 0 : 1;
}
