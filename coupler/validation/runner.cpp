// coupled_validate_runner NAME...: runs coupled validation cases by exact name (all when none is
// given) and prints the table; exit 1 if any fails. The same cases run under `mush validate`.
// coupled_validate_runner --consolidation key=value...: the consolidation case with settings
// changed (names of ConsolidationSettings, SI), for resolution and parameter studies.
#include "consolidation.hpp"
#include "register.hpp"

#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

int main(int argc, char** argv) {
    mush::validation::Registry registry;
    std::vector<std::string> args{"--exact"};
    if (argc >= 2 && std::strcmp(argv[1], "--consolidation") == 0) {
        mush::coupled::ConsolidationSettings s;
        for (int i = 2; i < argc; ++i) {
            const std::string a = argv[i];
            const auto eq = a.find('=');
            if (eq == std::string::npos) {
                std::fprintf(stderr, "expected key=value, got '%s'\n", argv[i]);
                return 2;
            }
            s.set(a.substr(0, eq), std::stod(a.substr(eq + 1)));
        }
        registry.add({"coupled.consolidation.study", "consolidation with changed settings", [s] {
                          return mush::coupled::run_consolidation("mush-dem", "mush-lbm",
                                                                  "coupled.consolidation.study", s);
                      }});
    } else {
        mush::coupled::register_validation(registry);
        args.insert(args.end(), argv + 1, argv + argc);
    }
    return mush::validation::command(registry, args, "coupled_validate_runner");
}
