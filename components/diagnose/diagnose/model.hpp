#pragma once
// The model interface of the measured-data loop (`mush diagnose`). A model adapter says what it
// predicts (observables, with the measurement and its noise floor), which parameters the base
// model fits, and which candidate effects it knows: named optional terms, each with its own
// parameters, switched off in the base model. The loop only ever calls predict(); it never knows
// what the observables or the effects mean, so the imaging model (step wedges: -ln T per step) and
// the grain-liquid model (profiles and e_norm from an ensemble of coupled runs) plug in the same
// way.
#include <filesystem>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace mush::diagnose {

struct ParameterSpec {
    std::string name;     // "mu_20s", "amplitude"
    std::string unit;     // SI: "1/m", "1"
    double off_value = 0; // effects: the value that switches the term off; base: the fit's start
    double step = 1e-3;   // finite-difference step (signatures, Jacobians) and the fit's scale
    std::string help;
    // The physically possible range (SI, same unit). The fit never leaves it: a parameter that
    // wants to go beyond stays at the bound, and the report says so with `bound_reason`
    // (e.g. a Hele-Shaw gap cannot be narrower than the grains the cell holds).
    double lower = -std::numeric_limits<double>::infinity();
    double upper = std::numeric_limits<double>::infinity();
    std::string bound_reason = {};
    bool at_bound(double v) const { return v <= lower || v >= upper; }
};

struct EffectSpec {
    std::string name;        // "scattered_background"
    std::string description; // one line: what the term does to the observables
    std::vector<ParameterSpec> parameters;
};

// The measured observables, one entry per observable.
struct Observables {
    std::vector<std::string> labels; // "20s step 0.5 mm"
    std::vector<double> values;      // the measurement
    std::vector<double> noise;       // noise floor, one standard deviation, same unit
    std::vector<double> scale;       // error metric = RMS over i of (measured - model) / scale
    std::vector<double> coordinate;  // abscissa for plots (thickness, position)
    std::vector<std::string> group;  // series for plots (data set, profile)
    std::string unit = "1", coordinate_name = "index", coordinate_unit = "1";
    // How well the noise itself is known. Observables of one pool share one estimate of their
    // noise with noise_dof degrees of freedom (an ensemble of N members pooled over n rows:
    // (N - 1) n). With 3 members the estimate is itself uncertain by tens of percent, and a
    // chi-square test that takes it as exact calls noise a residual (residual.hpp). Empty, or
    // a dof of 0: the noise is known (many replicates, a stated detector noise).
    std::vector<int> noise_pool;
    std::vector<double> noise_dof;
    // Empty, or per observable: its pool's rows are deviations from their own mean, so their
    // noise sums to zero over the pool (a profile's points less the profile's mean), and each
    // row's noise is a deviation's own spread (what pooling such rows' variances estimates).
    std::vector<bool> noise_centred;
    // Empty, or the covariance (n x n, row-major) of one draw of the noise, each row in units
    // of the noise its pool's estimate estimates (so a pool's mean diagonal is 1: a centred
    // profile's ends scatter more than its middle, and the pooled floor weighs them alike):
    // neighbouring points of a DIC profile, and the profiles of one assembly, move together.
    // With it the tests' null draws are correlated noise over a floor estimated from
    // noise_dof / (rows, less one where centred) independent draws of such a vector
    // (drop_test.hpp).
    std::vector<double> noise_covariance;
    // The share of the residual's noise variance that lies along one of the floor's own noise
    // vectors: an ensemble model whose prediction is the mean of P of the N assemblies its floor
    // pools has residual = (experiment - mean of N) - (mean of P - mean of N), the second term
    // one of the floor's N - 1 contrasts: (1/P - 1/N) / (1 + 1/P). 0: independent.
    double noise_residual_share = 0;
    std::string noise_source; // how the noise floor was measured (for the report)
    std::string error_metric; // what the error numbers measure (for summary.json)
    size_t size() const { return values.size(); }
};

// Values of all parameters of one model configuration: the base parameters and, for each
// candidate effect in candidate_effects() order, its parameters (its off values when it is off).
struct Configuration {
    std::vector<double> base;
    std::vector<std::vector<double>> effects;
};

class Model {
  public:
    virtual ~Model() = default;
    virtual std::string name() const = 0;
    virtual const Observables& measured() const = 0;
    virtual std::vector<ParameterSpec> base_parameters() const = 0;
    virtual std::vector<EffectSpec> candidate_effects() const = 0;
    // The model's prediction of every observable for one configuration (a model run).
    virtual std::vector<double> predict(const Configuration& c) const = 0;
    // Several configurations at once (Jacobians, signatures): an ensemble model runs them
    // concurrently. The default runs predict() one after the other.
    virtual std::vector<std::vector<double>>
    predict_many(const std::vector<Configuration>& cs) const;
    // The noise floor (one standard deviation per observable) under the hypothesis that this
    // configuration is the truth; the loop judges its final fit against it. The default is the
    // measurement's own noise (replicates do not depend on the model). An ensemble model whose
    // noise is the assemblies' spread returns the spread at this configuration: an effect can
    // make assemblies differ more (buoyant packs that rise spread 1.5 x more in their mean
    // displacement than packs at rest), and a residual at the truth is one more draw of that.
    virtual std::vector<double> noise_at(const Configuration& /*c*/) const {
        return measured().noise;
    }
    // The fit's Jacobian differences each parameter over this fraction of its declared step.
    // 1 for a model whose runs are noisy (a smaller difference would be the noise's); a
    // model that predicts by combining runs (piecewise linear between them) takes a small
    // one, since a whole step's chord crosses the next run's kink.
    virtual double jacobian_step_fraction() const { return 1.0; }
    // How noise_at() was measured, when it differs from measured().noise_source.
    virtual std::string noise_at_source() const { return {}; }
    // Model-specific facts for report.md / summary.json (e.g. the steps found and their sizes).
    virtual nlohmann::json describe() const { return nlohmann::json::object(); }
    // Model-specific section of report.md (markdown), e.g. how the observables were measured.
    virtual std::string report_section() const { return {}; }
    // Model-specific plots or files in the run directory, given the base and the final fit.
    virtual void write_artifacts(const std::filesystem::path& /*dir*/,
                                 const Configuration& /*base*/,
                                 const Configuration& /*final_fit*/) const {}

    // The configuration with every effect off and the base parameters at their start values.
    Configuration base_configuration() const;
};

} // namespace mush::diagnose
