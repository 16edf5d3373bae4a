#pragma once
// `mush-dem validate [names...] [--exact]`: runs this component's validation cases on their own
// (the project-wide `mush validate` driver runs the same registry).
namespace mush::dem::app {
int validate_command(int argc, char** argv);
}
