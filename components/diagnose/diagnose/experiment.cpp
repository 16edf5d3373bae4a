#include "diagnose/experiment.hpp"

#include "common/error.hpp"

#include <boost/program_options.hpp>
#include <cstdlib>
#include <fstream>

namespace mush::diagnose {

void declare_loop_options(Options& o) {
    o.real("diagnose.alpha", 1e-3, "1",
           "significance level: a candidate's chi2 drop must have a p-value below this", 0, 1,
           true);
    o.real("diagnose.min_explained_fraction", 0.05, "1",
           "a candidate must explain at least this fraction of chi2 to be added", 0, 1);
    o.integer("diagnose.max_combination", 2, "1", "candidates fitted together in attribution", 1,
              4);
    o.text("diagnose.attribution", "refit",
           "score candidates by a nonlinear refit with each switched on (refit) or by the linear "
           "projection onto their signatures only (linear, for expensive models)",
           {"refit", "linear"});
    o.integer("diagnose.null_draws", 20000, "1",
              "draws of pure noise from which a candidate's tests take their distributions where "
              "the noise floor is itself estimated (an ensemble's spread); 0: the chi-square and "
              "F distributions, the noise taken as exact (each draw holds one value per "
              "observable: 200000 draws of 40 are 64 MB, twice)",
              0, 200000);
    o.integer("diagnose.max_effects", 4, "1", "at most this many effects are added", 0, 20);
    o.real("diagnose.explained_factor", 1.5, "1",
           "the residual counts as explained when the error is within this x the noise floor", 1);
    o.real("diagnose.explained_p", 0.01, "1",
           "... and when a chi-square variable of its degrees of freedom exceeds its chi2 with at "
           "least this probability (0: the error factor alone)",
           0, 1);
    o.flag("diagnose.stop_at_noise", true,
           "add nothing to a residual that the verdict's test calls noise (error within "
           "diagnose.explained_factor of the floor, chi2 with the noise taken as exact at p >= "
           "diagnose.explained_p)");
}

LoopSettings loop_settings(const Options& o) {
    LoopSettings s;
    s.attribution.alpha = o.get_real("diagnose.alpha");
    s.attribution.min_explained_fraction = o.get_real("diagnose.min_explained_fraction");
    s.attribution.max_combination = int(o.get_integer("diagnose.max_combination"));
    s.attribution.refit = o.get_text("diagnose.attribution") == "refit";
    s.attribution.null_draws = int(o.get_integer("diagnose.null_draws"));
    s.max_effects = int(o.get_integer("diagnose.max_effects"));
    s.explained_factor = o.get_real("diagnose.explained_factor");
    s.explained_p = o.get_real("diagnose.explained_p");
    s.stop_at_noise = o.get_flag("diagnose.stop_at_noise");
    return s;
}

std::filesystem::path default_data_dir() {
    if (const char* d = std::getenv("MUSH_DATA_DIR"))
        return d;
    if (const char* s = std::getenv("MUSH_SOURCE_DIR"))
        return std::filesystem::path(s) / ".." / "shared" / "data";
    return MUSH_DIAGNOSE_DATA_DIR;
}

namespace {

std::string peek_kind(const std::filesystem::path& ini) {
    namespace po = boost::program_options;
    po::options_description desc;
    desc.add_options()("experiment.kind", po::value<std::string>());
    std::ifstream in(ini);
    if (!in)
        throw InputError("experiment: cannot read '" + ini.string() + "'");
    po::variables_map vm;
    try {
        po::store(po::parse_config_file(in, desc, /*allow_unregistered=*/true), vm);
    } catch (const std::exception& e) {
        throw InputError("experiment: '" + ini.string() + "': " + e.what());
    }
    if (!vm.count("experiment.kind"))
        throw InputError("experiment: '" + ini.string() + "' has no [experiment] kind");
    return vm["experiment.kind"].as<std::string>();
}

} // namespace

OpenedExperiment open_experiment(const std::filesystem::path& dir,
                                 const std::filesystem::path& model_ini,
                                 const std::vector<std::string>& overrides,
                                 const std::filesystem::path& data_root, bool build_model) {
    const auto ini = dir / "experiment.ini";
    if (!std::filesystem::exists(ini))
        throw InputError("experiment: '" + dir.string() + "' has no experiment.ini");
    OpenedExperiment out;
    out.kind = peek_kind(ini);
    const ExperimentKind* kind = nullptr;
    std::string known;
    for (const auto& k : experiment_kinds()) {
        known += (known.empty() ? "" : ", ") + k.name;
        if (k.name == out.kind)
            kind = &k;
    }
    if (!kind)
        throw InputError("experiment: '" + ini.string() + "': kind = '" + out.kind +
                         "' is not known; known kinds: " + known);
    Options o("mush diagnose", "measured-data loop");
    o.text("experiment.kind", "", "kind of experiment (picks the model)");
    o.text("experiment.data", "", "folder of the experiment's data, relative to the data dir");
    o.text("experiment.description", "", "what the experiment is");
    o.real("experiment.pixel_size", 0, "m", "detector pixel size", 0);
    declare_loop_options(o);
    kind->declare(o);
    o.parse_file(ini.string());
    if (!model_ini.empty())
        o.parse_file(model_ini.string());
    o.parse_args(overrides);
    out.settings = loop_settings(o);
    out.config = o.to_json();
    out.effective_ini = o.to_ini();
    if (build_model)
        out.model = kind->make(o, data_root);
    return out;
}

} // namespace mush::diagnose
