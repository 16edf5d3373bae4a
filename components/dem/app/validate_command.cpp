#include "app/validate_command.hpp"

#include "validation/register.hpp"

#include <string>
#include <vector>

namespace mush::dem::app {

int validate_command(int argc, char** argv) {
    mush::validation::Registry registry;
    register_validation(registry);
    return mush::validation::command(registry, {argv, argv + argc}, "mush-dem");
}

} // namespace mush::dem::app
