// `mush diagnose --experiment DIR [--model FILE.ini] --out DIR`: the measured-data loop
// (components/diagnose, docs/diagnose.md). The driver only forwards the arguments.
#include "commands.hpp"
#include "common/error.hpp"

#ifdef MUSH_HAVE_DIAGNOSE
namespace mush::diagnose {
int diagnose_command(const std::vector<std::string>& args);
namespace grain_liquid {
int synth_experiment_command(const std::vector<std::string>& args);
}
} // namespace mush::diagnose
#endif

namespace mush::driver {

int cmd_diagnose(const std::vector<std::string>& args) {
#ifdef MUSH_HAVE_DIAGNOSE
    return diagnose::diagnose_command(args);
#else
    (void)args;
    throw InputError("this mush was built without components/diagnose (mush diagnose)");
#endif
}

// `mush synth-experiment --truth FILE.ini --out DIR`: a synthetic grain-liquid experiment.
int cmd_synth_experiment(const std::vector<std::string>& args) {
#ifdef MUSH_HAVE_DIAGNOSE
    return diagnose::grain_liquid::synth_experiment_command(args);
#else
    (void)args;
    throw InputError("this mush was built without components/diagnose (mush synth-experiment)");
#endif
}

} // namespace mush::driver
