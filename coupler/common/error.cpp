#include "error.hpp"

#include <cstdio>
#include <exception>

namespace mush {

int run_main(const char* program, int (*body)(int, char**), int argc, char** argv) {
    try {
        return body(argc, argv);
    } catch (const InputError& e) {
        std::fprintf(stderr, "%s: error: %s\n", program, e.what());
        return 2;
    } catch (const RuntimeFailure& e) {
        std::fprintf(stderr, "%s: failed: %s\n", program, e.what());
        return 1;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "%s: failed: %s\n", program, e.what());
        return 1;
    }
}

} // namespace mush
