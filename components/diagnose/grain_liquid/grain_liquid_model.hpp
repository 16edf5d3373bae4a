#pragma once
// The grain-liquid model of a radiography experiment as a diagnose::Model.
// Observables: the profiles of analysis::analyse_experiment (Eq. 11's delta/u_p ahead of the
// plate, vertical displacement near the plate and far from it, horizontal displacement, XIP
// eps_vol) from the experiment's radiographs and, identically, from radiographs rendered of the
// model's coupled runs. The model prediction is the mean over an ensemble of assemblies (one per
// generation seed); the noise floor is the ensemble spread (pooled per profile) times
// sqrt(1 + 1/N): the experiment is one more assembly, the prediction a mean of N.
// Base parameter: the grains' sliding friction (the paper's calibrated contact friction).
// The prediction is linearised (runs are minutes, the loop needs many predictions): one
// ensemble at the base, one with friction moved by its step, one per effect parameter at its
// step (its signature); predict(c) is the base plus each signature scaled by its parameter's
// distance from off over its step. write_artifacts() then checks the fit with one ensemble of
// the real coupled model at the final configuration (verification.json: its error and e_norm).
#include "common/options.hpp"
#include "diagnose/model.hpp"
#include "grain_liquid/effects.hpp"
#include "grain_liquid/member.hpp"
#include "grain_liquid/setup.hpp"

#include <map>
#include <mutex>

namespace mush::diagnose::grain_liquid {

// The experiment's declared keys and the model's (setup.hpp).
void declare_grain_liquid_options(Options& o);

class GrainLiquidModel final : public Model {
  public:
    explicit GrainLiquidModel(const Options& o);

    std::string name() const override;
    const Observables& measured() const override { return obs_; }
    std::vector<ParameterSpec> base_parameters() const override;
    std::vector<EffectSpec> candidate_effects() const override;
    std::vector<double> predict(const Configuration& c) const override;
    std::vector<std::vector<double>>
    predict_many(const std::vector<Configuration>& cs) const override;
    std::vector<double> noise_at(const Configuration& c) const override;
    // The prediction is piecewise linear between ensembles at 1, 2, 4, .. steps: the fit's
    // Jacobian over a whole step from g = 0.89 m/s^2 took the slope of the segment beyond the
    // run at 1.0 (a pack floating off the plate) and stopped the fit 11% short of the truth.
    double jacobian_step_fraction() const override { return 0.01; }
    std::string noise_at_source() const override;
    nlohmann::json describe() const override;
    std::string report_section() const override;
    void write_artifacts(const std::filesystem::path& dir, const Configuration& base,
                         const Configuration& final_fit) const override;

    // Ensemble mean over the seeds of one configuration of the real model (no linearisation).
    struct Ensemble {
        std::vector<double> obs;   // kept observables
        std::vector<double> delta; // Eq. 11 scan delta/u_p
        std::vector<std::vector<double>> member_obs;
        double run_wall_s = 0, imaging_wall_s = 0;
    };
    Ensemble run_ensemble(const Knobs& k) const;
    Knobs knobs(const Configuration& c) const;
    // e_norm (Eq. 11, %) of a delta/u_p scan against the experiment's.
    double e_norm_against_experiment(const std::vector<double>& delta) const;

  private:
    // Unit runs of the linearisation: -1 friction, else (effect, parameter) flattened.
    const Ensemble& unit(int u) const;
    void ensure_units(const std::vector<int>& units) const;
    // The configuration of unit run `key`: the base with one parameter moved by its steps.
    Knobs signature_knobs(int key) const;
    // (observables, Eq. 11 scan) of the linearised model; combine_raw in profile points.
    std::pair<std::vector<double>, std::vector<double>> combine(const Configuration& c) const;
    std::pair<std::vector<double>, std::vector<double>>
    combine_raw(const Configuration& c) const;
    // Profile points -> observables (per profile its mean and the deviations from it).
    std::vector<double> transform(const std::vector<double>& kept) const;
    std::vector<std::vector<std::pair<size_t, double>>> rows_;
    std::vector<std::string> row_pool_; // rows that share a noise estimate: a profile's name
                                        // (its deviations) or "means of <quantity>"
    std::vector<bool> row_is_mean_;
    // Refuses a member workflow whose sample differs from the declared one by more than 25%.
    void check_sample_size(const std::filesystem::path& member_run) const;
    // The members' transformed observables less the transform of their mean, per row.
    std::vector<std::vector<double>>
    deviations_of(const std::vector<std::vector<double>>& member_obs) const;
    // Per-row noise (1 sigma) from member observables (kept profile points), pooled per profile,
    // for a prediction that is the mean of the first `predicting` of them.
    std::vector<double> noise_of(const std::vector<std::vector<double>>& member_obs,
                                 size_t predicting) const;
    // Observables::noise_covariance from the same member observables.
    std::vector<double>
    noise_covariance_of(const std::vector<std::vector<double>>& member_obs) const;

    Setup setup_;
    Frames frames_;
    std::vector<EffectDefinition> effects_;
    std::vector<std::pair<int, int>> unit_params_; // unit index -> (effect, parameter)
    Observables obs_;
    std::vector<size_t> kept_; // indices into the full profile set
    std::vector<double> experiment_delta_;
    Ensemble base_;
    // The base floor from the predicting assemblies alone (noise_at's reference).
    std::vector<double> base_noise_predicting_;
    mutable std::map<int, Ensemble> units_;
    mutable std::mutex mutex_;
    nlohmann::json facts_;
    std::filesystem::path experiment_dir_;
    Log* log_ = nullptr;
    mutable Log own_log_;
};

} // namespace mush::diagnose::grain_liquid

namespace mush::diagnose::grain_liquid {
// `mush synth-experiment --truth FILE.ini --out DIR` (synth_experiment.cpp). Returns the exit code.
int synth_experiment_command(const std::vector<std::string>& args);
} // namespace mush::diagnose::grain_liquid
