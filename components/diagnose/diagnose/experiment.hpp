#pragma once
// An experiment directory holds experiment.ini; its [experiment] kind picks the model adapter
// (experiment_kinds.cpp: one line per kind). The adapter declares its own INI keys; the
// experiment INI, then the model INI (optional), then command-line overrides set them.
#include "common/options.hpp"
#include "diagnose/loop.hpp"
#include "diagnose/model.hpp"

#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace mush::diagnose {

struct ExperimentKind {
    std::string name; // "stepwedge"
    std::string description;
    std::function<void(Options&)> declare; // the adapter's keys
    std::function<std::unique_ptr<Model>(const Options&, const std::filesystem::path& data_root)>
        make;
};

const std::vector<ExperimentKind>& experiment_kinds();

// [diagnose] keys of the loop and the settings they give.
void declare_loop_options(Options& opts);
LoopSettings loop_settings(const Options& opts);

// The shared data folder: $MUSH_DATA_DIR, else $MUSH_SOURCE_DIR/../shared/data, else the path
// configured at build time.
std::filesystem::path default_data_dir();

struct OpenedExperiment {
    std::string kind;
    std::unique_ptr<Model> model;
    LoopSettings settings;
    nlohmann::json config; // echo of every key with value, unit and source
    std::string effective_ini;
};

// Reads DIR/experiment.ini (InputError naming the file and what is missing), `model_ini` when
// not empty, then `overrides` (--section.key=value), and builds the model unless `build_model`
// is false (`--help`: the options and the effective INI only; building a grain-liquid model
// analyses the experiment and runs its base ensemble).
OpenedExperiment open_experiment(const std::filesystem::path& dir,
                                 const std::filesystem::path& model_ini,
                                 const std::vector<std::string>& overrides,
                                 const std::filesystem::path& data_root, bool build_model = true);

// `mush diagnose --experiment DIR [--model FILE.ini] --out DIR [--data_dir DIR]
// [--section.key=value ...]`: runs the loop and writes the run directory. Returns the exit code.
int diagnose_command(const std::vector<std::string>& args);

} // namespace mush::diagnose
