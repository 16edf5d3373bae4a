// Runs LBM validation cases by exact name and prints the table; exit 1 if any fails. Stands in
// for `mush validate NAME --exact` while the workflows driver does not exist.
#include "validation/register.hpp"

#include <cstdio>
#include <string>
#include <vector>

int main(int argc, char** argv) {
    mush::validation::Registry registry;
    mush::lbm::register_validation(registry);
    std::vector<std::string> args{"--exact"};
    args.insert(args.end(), argv + 1, argv + argc);
    return mush::validation::command(registry, args, "lbm_validate_runner");
}
