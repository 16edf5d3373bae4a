// The kinds of experiment `mush diagnose` knows: one entry per model adapter. A grain-liquid
// adapter adds {"grain_liquid", ..., declare_grain_liquid_options, make_grain_liquid_model}.
#include "diagnose/experiment.hpp"
#include "grain_liquid/grain_liquid_model.hpp"
#include "imaging/stepwedge_model.hpp"

namespace mush::diagnose {

const std::vector<ExperimentKind>& experiment_kinds() {
    static const std::vector<ExperimentKind> kinds{
        {"stepwedge", "radiographs of step wedges; imaging model (Beer-Lambert per data set)",
         imaging::declare_stepwedge_model_options,
         [](const Options& o, const std::filesystem::path& root) -> std::unique_ptr<Model> {
             return std::make_unique<imaging::StepWedgeModel>(o, root);
         }},
        {"grain_liquid", "radiographs of a pushed semi-solid sample; coupled LBM-DEM ensemble",
         grain_liquid::declare_grain_liquid_options,
         [](const Options& o, const std::filesystem::path&) -> std::unique_ptr<Model> {
             return std::make_unique<grain_liquid::GrainLiquidModel>(o);
         }},
    };
    return kinds;
}

} // namespace mush::diagnose
