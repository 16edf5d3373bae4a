#include "grain_liquid/grain_liquid_model.hpp"

#include "common/error.hpp"
#include "common/ini_text.hpp"
#include "common/plot.hpp"
#include "common/run_directory.hpp"
#include "tiff/tiff_io.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

namespace mush::diagnose::grain_liquid {

namespace fs = std::filesystem;

namespace {
std::string num(double v, const char* f = "%.4g") {
    char b[64];
    std::snprintf(b, sizeof b, f, v);
    return b;
}

// Signature ensembles: friction (key -1) at its step; effect parameter u at 2^octave steps
// (key u * 16 + octave, octaves 0..max_octave), or at -2^octave steps (key u * 16 + 8 + octave,
// the negative side of a two-sided effect).
// Octave 5 (32 steps) brackets gravity up to its bound (9.81 m/s^2 is 19.6 steps of 0.5; at
// 4 octaves the prediction beyond 8 m/s^2 was extrapolated from the 4-8 segment); the keys
// hold octaves up to 7.
constexpr int max_octave = 5;
int unit_key(int u, int octave, bool negative = false) {
    return u < 0 ? -1 : u * 16 + (negative ? 8 : 0) + octave;
}
int key_unit(int key) { return key / 16; }
double key_steps(int key) { return (key % 16 >= 8 ? -1.0 : 1.0) * std::pow(2.0, key % 8); }
// The octave whose run bounds w (in steps) from above: 0 for w <= 1, ceil(log2 w) beyond.
int octave_for(double w) {
    return w <= 1 ? 0 : std::min(max_octave, int(std::ceil(std::log2(w) - 1e-12)));
}
} // namespace

void declare_grain_liquid_options(Options& o) {
    analysis::declare_experiment_options(o, false);
    declare_setup_options(o);
}

GrainLiquidModel::GrainLiquidModel(const Options& o) : setup_(make_setup(o)) {
    if (o.config_files().empty())
        throw InputError("grain_liquid: the experiment has no experiment.ini");
    experiment_dir_ = fs::path(o.config_files().front()).parent_path();
    frames_.decl = analysis::experiment_declaration(o);
    const fs::path dir = experiment_dir_;
    const analysis::ImageStack raw = analysis::read_tiff(dir / o.get_text("experiment.stack"));
    const analysis::Image dark = analysis::read_tiff_image(dir / o.get_text("experiment.dark"));
    const analysis::Image open =
        analysis::read_tiff_image(dir / o.get_text("experiment.open_beam"));
    frames_.width_px = raw.width();
    frames_.height_px = raw.height();
    frames_.frames = int(raw.size());
    effects_ = make_effects(setup_.candidates, setup_, frames_.decl);
    for (size_t e = 0; e < effects_.size(); ++e)
        for (size_t p = 0; p < effects_[e].spec.parameters.size(); ++p)
            unit_params_.push_back({int(e), int(p)});
    fs::create_directories(setup_.cache);
    own_log_ = Log(setup_.cache / "model_log.txt");

    const double t0 = wall_seconds();
    const analysis::ExperimentAnalysis ea =
        analysis::analyse_experiment(raw, dark, open, frames_.decl, setup_.bins);
    const double t_exp = wall_seconds() - t0;
    experiment_delta_ = ea.delta_last.relative();

    // The base ensemble: the model's prediction at the base and its spread (the noise floor).
    Knobs k0;
    k0.friction = setup_.friction_start;
    std::vector<Job> jobs;
    for (long s : setup_.seeds)
        jobs.push_back({k0, s, uint64_t(1000 + s)});
    check_sample_size(generated_sample(setup_, setup_.seeds.front()));
    // Run in the same batch: the signatures every diagnosis asks for next (the base fit's
    // friction step, then each candidate parameter's first step). Batches of 3 members on
    // `grain_liquid.jobs` = 2 slots leave one slot idle for a whole member run each; one
    // batch of 3 x (2 + parameters) leaves at most one. The loop reads them from the cache.
    std::vector<Job> batch = jobs;
    std::vector<int> first_keys = {-1};
    for (size_t u = 0; u < unit_params_.size(); ++u)
        first_keys.push_back(unit_key(int(u), 0));
    for (int key : first_keys)
        for (long s : setup_.seeds)
            batch.push_back({signature_knobs(key), s, uint64_t(1000 + s)});
    for (long s : setup_.noise_seeds)
        batch.push_back({k0, s, uint64_t(1000 + s)});
    auto members = run_members(setup_, frames_, batch, &own_log_);
    // The assemblies of the noise floor alone: the batch's last ones.
    const std::vector<MemberResult> noise_members(
        members.end() - std::ptrdiff_t(setup_.noise_seeds.size()), members.end());
    members.resize(jobs.size());
    const size_t n_all = ea.profiles.size();
    const std::vector<MemberResult>* member_sets[] = {&members, &noise_members};
    for (const auto* set : member_sets)
        for (const auto& m : *set)
            if (m.profiles.size() != n_all)
                throw RuntimeFailure("grain_liquid: a member's profiles differ in size from the "
                                     "experiment's");
    for (size_t i = 0; i < n_all; ++i) {
        bool ok = std::isfinite(ea.profiles.value[i]);
        for (const auto* set : member_sets)
            for (const auto& m : *set)
                ok = ok && std::isfinite(m.profiles.value[i]);
        if (ok)
            kept_.push_back(i);
    }
    if (kept_.size() < 8)
        throw InputError("grain_liquid: only " + std::to_string(kept_.size()) +
                         " profile points are defined in both experiment and model (DIC found "
                         "too few valid points: check pixel size, grain size, field of view)");
    const double N = double(members.size());
    const double N_floor = N + double(noise_members.size());
    std::vector<double> mean(kept_.size(), 0.0);
    for (size_t q = 0; q < kept_.size(); ++q)
        for (const auto& m : members)
            mean[q] += m.profiles.value[kept_[q]] / N;
    base_.obs = mean;
    base_.delta.assign(experiment_delta_.size(), 0.0);
    for (const auto& m : members) {
        base_.member_obs.push_back({});
        for (size_t i : kept_)
            base_.member_obs.back().push_back(m.profiles.value[i]);
        for (size_t y = 0; y < base_.delta.size() && y < m.delta_relative.size(); ++y)
            base_.delta[y] += m.delta_relative[y] / N;
        base_.run_wall_s += m.run_wall_s;
        base_.imaging_wall_s += m.imaging_wall_s;
    }
    // Observables: per profile its mean and each point's deviation from it. Assemblies differ
    // most in how far the whole pack moves (a common mode of every point of a profile); as
    // separate observables with their own spread, that common mode counts once, not once per
    // point as it would with independent noise on the raw points.
    std::vector<std::string> groups;
    for (size_t i : kept_)
        if (std::find(groups.begin(), groups.end(), ea.profiles.group[i]) == groups.end())
            groups.push_back(ea.profiles.group[i]);
    std::vector<std::string> row_label, row_group;
    std::vector<double> row_coord;
    std::vector<bool> row_is_mean;
    for (const auto& g : groups) {
        std::vector<size_t> in;
        for (size_t q = 0; q < kept_.size(); ++q)
            if (ea.profiles.group[kept_[q]] == g)
                in.push_back(q);
        std::vector<std::pair<size_t, double>> mrow;
        double c = 0;
        for (size_t q : in) {
            mrow.push_back({q, 1.0 / double(in.size())});
            c += ea.profiles.coordinate_m[kept_[q]] / double(in.size());
        }
        rows_.push_back(mrow);
        row_pool_.push_back("means of " + ea.profiles.quantity[kept_[in.front()]]);
        row_label.push_back(g + " mean");
        row_group.push_back(g + " mean");
        row_coord.push_back(c);
        row_is_mean.push_back(true);
        if (in.size() < 2)
            continue;
        for (size_t q : in) {
            std::vector<std::pair<size_t, double>> r;
            for (size_t q2 : in)
                r.push_back({q2, (q2 == q ? 1.0 : 0.0) - 1.0 / double(in.size())});
            rows_.push_back(r);
            row_pool_.push_back(g);
            row_label.push_back(ea.profiles.labels[kept_[q]] + " - mean");
            row_group.push_back(g);
            row_coord.push_back(ea.profiles.coordinate_m[kept_[q]]);
            row_is_mean.push_back(false);
        }
    }
    row_is_mean_ = row_is_mean;
    // The floor: the spread of every assembly at the base, the predicting ones and those run
    // for the noise alone. Three assemblies alone gave it 2 degrees of freedom per row, and
    // neighbouring rows of a profile, and the profiles of one assembly, move together: 13
    // null experiments against 3 assemblies read 2 of 13 "unexplained" (docs/diagnose.md).
    std::vector<std::vector<double>> floor_obs = base_.member_obs;
    for (const auto& m : noise_members) {
        floor_obs.push_back({});
        for (size_t i : kept_)
            floor_obs.back().push_back(m.profiles.value[i]);
    }
    const std::vector<double> sigma = noise_of(floor_obs, members.size());
    base_noise_predicting_ = noise_of(base_.member_obs, members.size());
    std::vector<double> exp_kept;
    for (size_t i : kept_)
        exp_kept.push_back(ea.profiles.value[i]);
    const std::vector<double> exp_t = transform(exp_kept);
    for (size_t r = 0; r < rows_.size(); ++r) {
        obs_.labels.push_back(row_label[r]);
        obs_.values.push_back(exp_t[r]);
        obs_.noise.push_back(sigma[r]);
        // The error is measured in units of each observable's noise: the profiles' means and
        // their deviations differ in spread by a factor of 3, and an unweighted RMS would be
        // the noisiest observables' alone.
        obs_.scale.push_back(sigma[r]);
        obs_.coordinate.push_back(row_coord[r]);
        obs_.group.push_back(row_group[r]);
    }
    // How well each pool's noise is known: N - 1 degrees of freedom per member set, per mean
    // pooled (one per profile) or per deviation row less the one its centring takes.
    std::map<std::string, std::pair<int, bool>> pool_rows; // rows, of means
    for (size_t r = 0; r < rows_.size(); ++r) {
        auto& p = pool_rows[row_pool_[r]];
        p.first += 1;
        p.second = row_is_mean_[r];
    }
    for (size_t r = 0; r < rows_.size(); ++r) {
        const auto [n, means] = pool_rows[row_pool_[r]];
        obs_.noise_pool.push_back(
            int(std::distance(pool_rows.begin(), pool_rows.find(row_pool_[r]))));
        obs_.noise_dof.push_back((N_floor - 1) * std::max(1, means ? n : n - 1));
        obs_.noise_centred.push_back(!means);
    }
    obs_.noise_covariance = noise_covariance_of(floor_obs);
    // The residual's noise shares the predicting assemblies' mean with the floor's estimate.
    obs_.noise_residual_share = (1 / N - 1 / N_floor) / (1 + 1 / N);
    obs_.unit = "1";
    obs_.coordinate_name = "position (x across, Y ahead of the plate)";
    obs_.coordinate_unit = "m";
    obs_.noise_source =
        "ensemble spread of " + std::to_string(floor_obs.size()) +
        " assemblies at the base (generation seeds " + o.get_text("grain_liquid.seeds") +
        (noise_members.empty()
             ? std::string()
             : ", and " + o.get_text("grain_liquid.noise_seeds") + " for the noise alone") +
        "), pooled per profile (the means: per quantity, each at least its own), x sqrt(1 + 1/" +
        std::to_string(members.size()) + "): the prediction is the mean of the first " +
        std::to_string(members.size());
    obs_.error_metric = "RMS over the observables of (measured - model) / noise (profile means "
                        "and deviations of displacement / push-plate displacement and eps_vol)";
    facts_ = {{"experiment", fs::absolute(experiment_dir_).string()},
              {"frames", frames_.frames},
              {"field_of_view_px", {frames_.width_px, frames_.height_px}},
              {"pixel_size_m", frames_.decl.pixel_size_m},
              {"plate_displacement_last_m", ea.plate_displacement_m.back()},
              {"experiment_g_S0", ea.g_S0},
              {"experiment_L_alloy0_m", ea.L_alloy0_m},
              {"experiment_dic_valid_fraction", ea.dic_valid_fraction},
              {"dic_subset_px", ea.subset_px},
              {"dic_step_px", ea.step_px},
              {"experiment_analysis_wall_s", t_exp},
              // The stage's drift the fiducials measured and the pipeline took out (empty
              // when the experiment declares no markers), per frame from frame 0.
              {"experiment_drift_x_m", ea.drift_x_m},
              {"experiment_drift_y_m", ea.drift_y_m},
              {"experiment_drift_marker_spread_m", ea.drift_spread_m},
              {"seeds", setup_.seeds},
              {"noise_seeds", setup_.noise_seeds},
              {"observables_kept", kept_.size()},
              {"observables_total", n_all},
              {"e_norm_base_percent", e_norm_against_experiment(base_.delta)},
              {"base_ensemble_wall_s", wall_seconds() - t0 - t_exp},
              {"workflow", fs::absolute(setup_.workflow).string()},
              {"cache", setup_.cache.string()}};
}

// Each member's observables, transformed to rows, less the rows of the members' mean: what both
// the floor (noise_of) and its correlation (noise_covariance_of) are estimated from.
std::vector<std::vector<double>>
GrainLiquidModel::deviations_of(const std::vector<std::vector<double>>& member_obs) const {
    const double N = double(member_obs.size());
    std::vector<double> kept_mean(kept_.size(), 0.0);
    for (const auto& mo : member_obs)
        for (size_t q = 0; q < kept_.size(); ++q)
            kept_mean[q] += mo[q] / N;
    const std::vector<double> tmean = transform(kept_mean);
    std::vector<std::vector<double>> dev;
    for (const auto& mo : member_obs) {
        dev.push_back(transform(mo));
        for (size_t r = 0; r < rows_.size(); ++r)
            dev.back()[r] -= tmean[r];
    }
    return dev;
}

// Noise: ensemble variance of each row, pooled over the rows of a profile (deviations) or over
// the means of the profiles of one quantity (the four displacement / u_p profiles; eps_vol's
// alone), times (1 + 1/N): the experiment is one more assembly, the model a mean of the N
// `predicting` ones (the first N of member_obs; the rest ran for the noise alone). A
// profile mean's noise is never below its own variance. Pooled over unlike quantities, the
// noisiest set every mean's floor: at 5 d eps_vol's spread (0.4) made the displacement means'
// floor 1.15 u_p, and how far the pack moves counted for nothing.
std::vector<double> GrainLiquidModel::noise_of(const std::vector<std::vector<double>>& member_obs,
                                               size_t predicting) const {
    const double N = double(member_obs.size());
    const std::vector<std::vector<double>> dev = deviations_of(member_obs);
    std::map<std::string, std::pair<double, int>> pooled;
    std::vector<double> row_var(rows_.size(), 0.0);
    for (size_t r = 0; r < rows_.size(); ++r) {
        for (const auto& d : dev)
            row_var[r] += std::pow(d[r], 2) / (N - 1);
        auto& g = pooled[row_pool_[r]];
        g.first += row_var[r];
        g.second += 1;
    }
    std::vector<double> sigma(rows_.size());
    for (size_t r = 0; r < rows_.size(); ++r) {
        const auto& g = pooled[row_pool_[r]];
        const double var = row_is_mean_[r] ? std::max(g.first / g.second, row_var[r])
                                           : g.first / g.second;
        sigma[r] = std::max(std::sqrt(var) * std::sqrt(1 + 1 / double(predicting)), 1e-6);
    }
    return sigma;
}

// The covariance of the observables' noise (Observables::noise_covariance), from the same
// assemblies as the floor: a DIC profile's neighbouring points share grains (their deviations
// correlate 0.3-0.7 at one bin, docs/diagnose.md), and one assembly's profile means move
// together (0.5-0.8). Per pool of deviations a covariance that depends on the distance alone,
// in bins along the profile (the assemblies' products at each distance pooled over the
// profile, a gap counted as the missing bins it is: the principal part of a positive
// semi-definite Toeplitz matrix), centred as the rows are and scaled to a mean variance of 1
// (the pooled floor's unit: a centred profile's ends scatter more than its middle); the means
// of one quantity, their sample correlation where the assemblies are enough to estimate it
// (2 more than the means), else none. Pools are taken as independent of each other.
std::vector<double>
GrainLiquidModel::noise_covariance_of(const std::vector<std::vector<double>>& member_obs) const {
    const size_t N = member_obs.size(), n = rows_.size();
    const std::vector<std::vector<double>> dev = deviations_of(member_obs);
    std::map<std::string, std::vector<size_t>> pools;
    for (size_t r = 0; r < n; ++r)
        pools[row_pool_[r]].push_back(r);
    const double K = double(N) - 1;
    std::vector<double> R(n * n, 0.0);
    for (const auto& [name, idx] : pools) {
        const auto np = Eigen::Index(idx.size());
        const bool centred = !row_is_mean_[idx.front()];
        // Without an estimate: independent rows, centred where the rows are.
        Eigen::MatrixXd C = Eigen::MatrixXd::Identity(np, np);
        if (centred && np > 1)
            C = (C - Eigen::MatrixXd::Constant(np, np, 1.0 / double(np))) *
                (double(np) / double(np - 1));
        if (!centred && np > 1 && K >= double(np) + 2) {
            Eigen::MatrixXd S = Eigen::MatrixXd::Zero(np, np);
            for (const auto& d : dev)
                for (Eigen::Index a = 0; a < np; ++a)
                    for (Eigen::Index b = 0; b < np; ++b)
                        S(a, b) += d[idx[size_t(a)]] * d[idx[size_t(b)]] / K;
            const Eigen::VectorXd sd = S.diagonal().cwiseSqrt();
            if (sd.minCoeff() > 0)
                C = sd.cwiseInverse().asDiagonal() * S * sd.cwiseInverse().asDiagonal();
        } else if (centred && np > 2) {
            // Distances in bins: the coordinate steps over the smallest one.
            double bin = HUGE_VAL;
            for (Eigen::Index a = 1; a < np; ++a) {
                const double step =
                    std::abs(obs_.coordinate[idx[size_t(a)]] - obs_.coordinate[idx[size_t(a - 1)]]);
                if (step > 0)
                    bin = std::min(bin, step);
            }
            std::vector<size_t> lag(size_t(np * np), 0);
            size_t most = 0;
            for (Eigen::Index a = 0; a < np; ++a)
                for (Eigen::Index b = 0; b < np; ++b) {
                    const double dist =
                        std::abs(obs_.coordinate[idx[size_t(a)]] - obs_.coordinate[idx[size_t(b)]]);
                    const size_t l = std::isfinite(bin) ? size_t(std::lround(dist / bin))
                                                        : size_t(std::abs(a - b));
                    lag[size_t(a * np + b)] = l;
                    most = std::max(most, l);
                }
            std::vector<double> gamma(most + 1, 0.0);
            for (const auto& d : dev)
                for (Eigen::Index a = 0; a < np; ++a)
                    for (Eigen::Index b = a; b < np; ++b)
                        gamma[lag[size_t(a * np + b)]] +=
                            d[idx[size_t(a)]] * d[idx[size_t(b)]] / (K * double(np));
            Eigen::MatrixXd T(np, np);
            for (Eigen::Index a = 0; a < np; ++a)
                for (Eigen::Index b = 0; b < np; ++b)
                    T(a, b) = gamma[lag[size_t(a * np + b)]];
            const Eigen::MatrixXd P = Eigen::MatrixXd::Identity(np, np) -
                                      Eigen::MatrixXd::Constant(np, np, 1.0 / double(np));
            const Eigen::MatrixXd M = P * T * P;
            const double mean_var = M.diagonal().mean();
            if (mean_var > 0)
                C = M / mean_var;
        }
        for (Eigen::Index a = 0; a < np; ++a)
            for (Eigen::Index b = 0; b < np; ++b)
                R[idx[size_t(a)] * n + idx[size_t(b)]] = C(a, b);
    }
    return R;
}

std::vector<double> GrainLiquidModel::noise_at(const Configuration& c) const {
    // With every effect off the base ensemble's spread is the noise (a refitted friction is
    // the base model's own parameter: its ensemble is not rerun for the noise).
    Knobs k = knobs(c), k0 = knobs(base_configuration());
    k.friction = k0.friction;
    if (k == k0)
        return obs_.noise;
    // The ensemble of the real model at c (write_artifacts' verification ensemble: cached).
    const auto& at = run_ensemble(knobs(c)).member_obs;
    std::vector<double> sigma = noise_of(at, at.size());
    // Its predicting assemblies alone: the base floor scaled by how their spread changed
    // (the same assemblies at both configurations, so the ratio is far steadier than either).
    if (!setup_.noise_seeds.empty())
        for (size_t r = 0; r < sigma.size(); ++r)
            sigma[r] *= obs_.noise[r] / base_noise_predicting_[r];
    return sigma;
}

std::string GrainLiquidModel::noise_at_source() const {
    if (!setup_.noise_seeds.empty())
        return "the base floor scaled per row by the spread of the " +
               std::to_string(setup_.seeds.size()) +
               " predicting assemblies run at the final configuration (the real model, not the "
               "linearised one) over their spread at the base, pooled as the base noise";
    return "ensemble spread of the " + std::to_string(setup_.seeds.size()) +
           " assemblies run at the final configuration (the real model, not the linearised "
           "one), pooled as the base noise";
}

void GrainLiquidModel::check_sample_size(const fs::path& member_run) const {
    // A member of another size models another experiment: its profiles are binned over the
    // same field of view, but the pack beside and above it, how far the push reaches and the
    // number of grains the noise floor averages over are not the experiment's.
    const SampleExtent e = sample_extent(member_run);
    const auto& d = frames_.decl;
    const std::pair<const char*, std::pair<double, double>> sizes[] = {
        {"width", {d.sample_width_m, e.width()}}, {"height", {d.sample_height_m, e.height()}}};
    for (const auto& [what, wm] : sizes) {
        const auto [declared, member] = wm;
        if (declared > 0 && std::abs(member / declared - 1) > 0.25)
            throw InputError(
                "grain_liquid.workflow: the ensemble's sample (" + setup_.workflow.string() +
                ") is " + num(member) + " m in " + what + ", the experiment's [sample] " + what +
                " is " + num(declared) + " m: the model would be of another sample. Use a member "
                "workflow of the experiment's size (workflows/experiments/grain_liquid: "
                "member.ini is case C at scale 0.2, 1.5 x 2.1 mm; member_600.ini at scale 0.35, "
                "2.5 x 3.6 mm), or set its [dem:sample] scale.");
    }
}

std::string GrainLiquidModel::name() const {
    // The members' liquid and grain engines, as their workflow names them.
    const auto liquid = ini_lookup(setup_.workflow_text, "components", "lbm").value_or("mush-lbm");
    const auto grains = ini_lookup(setup_.workflow_text, "components", "dem").value_or("mush-dem");
    return "grain-liquid: coupled ensemble (" + liquid + " + " + grains + ") of " +
           std::to_string(setup_.seeds.size()) + " assemblies" +
           (setup_.noise_seeds.empty() ? std::string()
                                       : " (and " + std::to_string(setup_.noise_seeds.size()) +
                                             " more at the base for the noise floor)") +
           ", imaged by XIP + DIC";
}

std::vector<ParameterSpec> GrainLiquidModel::base_parameters() const {
    ParameterSpec friction{"friction", "1", setup_.friction_start, setup_.friction_step,
                           "grain sliding friction (dem.friction; the paper calibrates it)"};
    friction.lower = 0; // the fit used to report -0.077 (gravity fixture) with the prediction
    friction.bound_reason = "a Coulomb friction coefficient is not negative";
    return {friction};
}

std::vector<EffectSpec> GrainLiquidModel::candidate_effects() const {
    std::vector<EffectSpec> out;
    for (const auto& e : effects_)
        out.push_back(e.spec);
    return out;
}

Knobs GrainLiquidModel::knobs(const Configuration& c) const {
    Knobs k;
    k.friction = c.base.empty() ? setup_.friction_start : std::max(0.0, c.base[0]);
    for (size_t e = 0; e < effects_.size() && e < c.effects.size(); ++e) {
        bool on = false;
        for (size_t p = 0; p < c.effects[e].size(); ++p) {
            const double off = effects_[e].spec.parameters[p].off_value;
            on = on || (effects_[e].one_sided ? c.effects[e][p] > off : c.effects[e][p] != off);
        }
        if (on)
            effects_[e].apply(k, c.effects[e]);
    }
    return k;
}

GrainLiquidModel::Ensemble GrainLiquidModel::run_ensemble(const Knobs& k) const {
    std::vector<Job> jobs;
    for (long s : setup_.seeds)
        jobs.push_back({k, s, uint64_t(1000 + s)});
    const auto members = run_members(setup_, frames_, jobs, &own_log_);
    Ensemble en;
    const double N = double(members.size());
    en.obs.assign(kept_.size(), 0.0);
    en.delta.assign(experiment_delta_.size(), 0.0);
    // A profile point a member could not measure (DIC lost it) takes the mean of the members
    // that did, and the base value only when none did. (The base value alone put a buoyant
    // pack's far corner at 0.2 u_p where its measured members read 0.93: a 7.7 sigma residual
    // that the fit of g avoided by fitting g 21% low.)
    std::vector<double> measured_mean(kept_.size(), 0.0);
    for (size_t q = 0; q < kept_.size(); ++q) {
        int n = 0;
        for (const auto& m : members)
            if (std::isfinite(m.profiles.value.at(kept_[q]))) {
                measured_mean[q] += m.profiles.value.at(kept_[q]);
                ++n;
            }
        measured_mean[q] = n ? measured_mean[q] / n : base_.obs[q];
    }
    for (const auto& m : members) {
        en.member_obs.push_back({});
        for (size_t q = 0; q < kept_.size(); ++q) {
            double v = m.profiles.value.at(kept_[q]);
            if (!std::isfinite(v))
                v = measured_mean[q];
            en.obs[q] += v / N;
            en.member_obs.back().push_back(v);
        }
        for (size_t y = 0; y < en.delta.size(); ++y) {
            const double v = y < m.delta_relative.size() ? m.delta_relative[y] : NAN;
            en.delta[y] += (std::isfinite(v) ? v : base_.delta[y]) / N;
        }
        en.run_wall_s += m.run_wall_s;
        en.imaging_wall_s += m.imaging_wall_s;
    }
    return en;
}

Knobs GrainLiquidModel::signature_knobs(int key) const {
    Configuration c = base_configuration();
    if (key < 0)
        c.base[0] += setup_.friction_step;
    else {
        const auto [e, p] = unit_params_[size_t(key_unit(key))];
        c.effects[size_t(e)][size_t(p)] +=
            effects_[size_t(e)].spec.parameters[size_t(p)].step * key_steps(key);
    }
    return knobs(c);
}

void GrainLiquidModel::ensure_units(const std::vector<int>& keys) const {
    std::vector<int> missing;
    {
        std::lock_guard<std::mutex> g(mutex_);
        for (int k : keys)
            if (!units_.count(k) && std::find(missing.begin(), missing.end(), k) == missing.end())
                missing.push_back(k);
    }
    if (missing.empty())
        return;
    // All missing signature ensembles in one batch, so that they run concurrently.
    std::vector<Job> jobs;
    std::vector<Knobs> ks;
    for (int key : missing) {
        ks.push_back(signature_knobs(key));
        for (long s : setup_.seeds)
            jobs.push_back({ks.back(), s, uint64_t(1000 + s)});
    }
    run_members(setup_, frames_, jobs, &own_log_); // fills the cache; read back below
    for (size_t i = 0; i < missing.size(); ++i) {
        Ensemble en = run_ensemble(ks[i]);
        std::lock_guard<std::mutex> g(mutex_);
        units_[missing[i]] = std::move(en);
    }
}

const GrainLiquidModel::Ensemble& GrainLiquidModel::unit(int key) const {
    std::lock_guard<std::mutex> g(mutex_);
    return units_.at(key);
}

std::pair<std::vector<double>, std::vector<double>>
GrainLiquidModel::combine(const Configuration& c) const {
    auto [obs, delta] = combine_raw(c);
    return {transform(obs), delta};
}

std::vector<double> GrainLiquidModel::transform(const std::vector<double>& kept) const {
    std::vector<double> out;
    for (const auto& row : rows_) {
        double v = 0;
        for (const auto& [q, w] : row)
            v += w * kept[q];
        out.push_back(v);
    }
    return out;
}

std::pair<std::vector<double>, std::vector<double>>
GrainLiquidModel::combine_raw(const Configuration& c) const {
    std::vector<double> obs = base_.obs, delta = base_.delta;
    // Adds w x (a - b) of two ensembles (b: the base when null).
    auto add = [&](double w, const Ensemble& a, const Ensemble* b) {
        if (w == 0)
            return;
        const Ensemble& bb = b ? *b : base_;
        for (size_t q = 0; q < obs.size(); ++q)
            obs[q] += w * (a.obs[q] - bb.obs[q]);
        for (size_t y = 0; y < delta.size(); ++y)
            delta[y] += w * (a.delta[y] - bb.delta[y]);
    };
    // Coulomb friction has no negative values: below 0 the prediction is that of 0 (the
    // linearised friction signature would otherwise let the fit take a residual it cannot
    // explain onto an unphysical friction; the side-wall fixture fitted -0.12)
    const double wf =
        (std::max(0.0, c.base.at(0)) - setup_.friction_start) / setup_.friction_step;
    if (wf != 0)
        add(wf, unit(-1), nullptr);
    for (size_t u = 0; u < unit_params_.size(); ++u) {
        const auto [e, p] = unit_params_[u];
        const ParameterSpec& s = effects_[size_t(e)].spec.parameters[size_t(p)];
        double w = (c.effects.at(size_t(e)).at(size_t(p)) - s.off_value) / s.step;
        const bool two_sided = !effects_[size_t(e)].one_sided;
        if (two_sided && !effects_[size_t(e)].piecewise) {
            if (w != 0)
                add(w, unit(unit_key(int(u), 0)), nullptr); // two-sided: linear in its step
            continue;
        }
        // One-sided effects (gravity with the declared alloy's densities, a wall, a friction)
        // have no negative amplitude: below off they predict what off does. Above, the
        // prediction is piecewise linear through the runs at 1, 2, 4, ... steps (each run at
        // a larger amplitude is made when the fit first asks beyond the last one), so a fitted
        // amplitude is bracketed by real runs, not extrapolated from the first step. A
        // two-sided piecewise effect (a tilt) does the same on each side with its own runs.
        if (!two_sided)
            w = std::max(0.0, w);
        if (w == 0)
            continue;
        if (!effects_[size_t(e)].piecewise) {
            add(w, unit(unit_key(int(u), 0)), nullptr);
            continue;
        }
        const bool neg = w < 0;
        const double aw = std::abs(w);
        const int k = octave_for(aw);
        const double lo = k == 0 ? 0.0 : std::pow(2.0, k - 1), hi = std::pow(2.0, k);
        const Ensemble& a = unit(unit_key(int(u), k, neg));
        const Ensemble* b = k == 0 ? nullptr : &unit(unit_key(int(u), k - 1, neg));
        // base + (b - base) + (|w| - lo) / (hi - lo) (a - b)
        if (b)
            add(1.0, *b, nullptr);
        add((aw - lo) / (hi - lo), a, b);
    }
    return {obs, delta};
}

std::vector<std::vector<double>>
GrainLiquidModel::predict_many(const std::vector<Configuration>& cs) const {
    std::vector<int> needed;
    for (const auto& c : cs) {
        if (c.base.at(0) != setup_.friction_start)
            needed.push_back(-1);
        for (size_t u = 0; u < unit_params_.size(); ++u) {
            const auto [e, p] = unit_params_[u];
            const ParameterSpec& s = effects_[size_t(e)].spec.parameters[size_t(p)];
            const double w = (c.effects.at(size_t(e)).at(size_t(p)) - s.off_value) / s.step;
            if (w == 0 || (effects_[size_t(e)].one_sided && w < 0))
                continue;
            const bool piecewise = effects_[size_t(e)].piecewise;
            const int k = piecewise ? octave_for(std::abs(w)) : 0;
            for (int o = std::max(0, k - 1); o <= k; ++o)
                needed.push_back(unit_key(int(u), o, piecewise && w < 0));
        }
    }
    ensure_units(needed);
    std::vector<std::vector<double>> out;
    for (const auto& c : cs)
        out.push_back(combine(c).first);
    return out;
}

std::vector<double> GrainLiquidModel::predict(const Configuration& c) const {
    return predict_many({c}).front();
}

double GrainLiquidModel::e_norm_against_experiment(const std::vector<double>& delta) const {
    double s = 0;
    size_t n = 0;
    for (size_t y = 0; y < delta.size() && y < experiment_delta_.size(); ++y)
        if (std::isfinite(delta[y]) && std::isfinite(experiment_delta_[y])) {
            s += std::fabs(delta[y] - experiment_delta_[y]);
            ++n;
        }
    return n ? 100 * s / double(n) : NAN;
}

nlohmann::json GrainLiquidModel::describe() const {
    nlohmann::json j = facts_;
    nlohmann::json sig = nlohmann::json::object();
    std::lock_guard<std::mutex> g(mutex_);
    for (const auto& [u, en] : units_) {
        double s2 = 0;
        const auto a = transform(en.obs), b = transform(base_.obs);
        for (size_t q = 0; q < a.size(); ++q)
            s2 += std::pow((a[q] - b[q]) / obs_.noise[q], 2);
        const int up = u < 0 ? -1 : key_unit(u);
        const std::string name =
            u < 0 ? "friction"
                  : effects_[size_t(unit_params_[size_t(up)].first)].spec.name + "." +
                        effects_[size_t(unit_params_[size_t(up)].first)]
                            .spec.parameters[size_t(unit_params_[size_t(up)].second)]
                            .name +
                        " x" + num(u < 0 ? 1.0 : key_steps(u));
        sig[name] = {{"signature_chi2_at_step", s2},
                     {"run_wall_s", en.run_wall_s},
                     {"imaging_wall_s", en.imaging_wall_s}};
    }
    j["signatures"] = sig;
    return j;
}

std::string GrainLiquidModel::report_section() const {
    std::ostringstream o;
    o << "## Grain-liquid model\n\n"
      << "Experiment: `" << facts_.value("experiment", "") << "`, " << frames_.frames
      << " frames of " << frames_.width_px << " x " << frames_.height_px << " px ("
      << num(frames_.decl.pixel_size_m * 1e6) << " um), plate travel "
      << num(facts_.value("plate_displacement_last_m", 0.0) * 1e6)
      << " um. Ensemble: " << setup_.seeds.size() << " assemblies predict (their mean), "
      << setup_.seeds.size() + setup_.noise_seeds.size()
      << " at the base give the noise floor (their spread), workflow `" << setup_.workflow.string()
      << "`; every member is rendered with the detector and analysed by the same XIP + DIC "
         "pipeline as the experiment.\n\n"
      << "e_norm (Eq. 11) of the base ensemble against the experiment: **"
      << num(facts_.value("e_norm_base_percent", NAN)) << " %**.\n\n"
      << "The prediction is linearised: base ensemble plus each signature ensemble (its "
         "parameter at its step) scaled; `verification.json` holds one ensemble of the real "
         "model at the final configuration.\n\n"
      << "| signature | chi2 of (step - base) / noise | run s (sum over members) "
         "|\n|---|---|---|\n";
    const auto d = describe();
    for (const auto& [name, s] : d["signatures"].items())
        o << "| " << name << " | " << num(s.value("signature_chi2_at_step", 0.0)) << " | "
          << num(s.value("run_wall_s", 0.0)) << " |\n";
    return o.str();
}

void GrainLiquidModel::write_artifacts(const fs::path& dir, const Configuration& base,
                                       const Configuration& final_fit) const {
    const auto [base_obs, base_delta] = combine(base);
    const auto [fin_obs, fin_delta] = combine(final_fit);
    nlohmann::json v = {{"e_norm_base_percent", e_norm_against_experiment(base_delta)},
                        {"e_norm_final_linearised_percent", e_norm_against_experiment(fin_delta)}};
    // One ensemble of the real coupled model at the final configuration.
    const Knobs k = knobs(final_fit);
    std::vector<double> ver_obs;
    if (knobs(base) != k) {
        const double t0 = wall_seconds();
        const Ensemble en = run_ensemble(k);
        double s2 = 0, n2 = 0;
        ver_obs = transform(en.obs);
        for (size_t q = 0; q < ver_obs.size(); ++q) {
            s2 += std::pow((obs_.values[q] - ver_obs[q]) / obs_.scale[q], 2);
            n2 += std::pow(obs_.noise[q] / obs_.scale[q], 2);
        }
        v["verification_error"] = std::sqrt(s2 / double(ver_obs.size()));
        v["noise_floor"] = std::sqrt(n2 / double(ver_obs.size()));
        v["e_norm_final_run_percent"] = e_norm_against_experiment(en.delta);
        v["verification_wall_s"] = wall_seconds() - t0;
    }
    write_file_atomic(dir / "verification.json", v.dump(2));
    std::ostringstream csv;
    const std::vector<double> noise_final = noise_at(final_fit);
    csv << "label,group,coordinate_m,measured,noise,noise_final,base,final,final_run\n";
    for (size_t q = 0; q < obs_.size(); ++q)
        csv << obs_.labels[q] << "," << obs_.group[q] << "," << obs_.coordinate[q] << ","
            << obs_.values[q] << "," << obs_.noise[q] << "," << noise_final[q] << ","
            << base_obs[q] << "," << fin_obs[q] << "," << (ver_obs.empty() ? NAN : ver_obs[q])
            << "\n";
    write_file_atomic(dir / "grain_liquid_profiles.csv", csv.str());
    std::ostringstream dat;
    dat << "# Y_m experiment base final (delta/u_p, Eq. 11 scan)\n";
    for (size_t y = 0; y < experiment_delta_.size(); y += 10)
        dat << frames_.decl.mean_grain_size_m + 1e-6 * double(y) << " " << experiment_delta_[y]
            << " " << base_delta[y] << " " << fin_delta[y] << "\n";
    write_file_atomic(dir / "delta_profile.dat", dat.str());
    draw_plot(dir, "delta_profile",
              gnuplot_preamble("delta_profile") +
                  "set xlabel 'Y ahead of the plate [m]'\nset ylabel 'delta / u_p'\n"
                  "plot 'delta_profile.dat' u 1:2 w l lw 2 t 'experiment', '' u 1:3 w l t "
                  "'base model', '' u 1:4 w l t 'final model'\n");
}

} // namespace mush::diagnose::grain_liquid
