#include "paper/paper_analysis.hpp"

#include "common/error.hpp"
#include "common/progress.hpp"
#include "exchange/node_kind.hpp"
#include "measure/measurement_circle.hpp"
#include "paper/dem_state.hpp"
#include "paper/liquid_field.hpp"

#include <algorithm>
#include <cmath>
#include <hdf5.h>
#include <limits>
#include <numbers>
#include <omp.h>

namespace mush::analysis::paper {

std::string q_convention(bool deviator) {
    const std::string stress = " (N/m; the contact (effective) stress of the grains, "
                               "compression positive)";
    return deviator ? "q = s1 - s2, p' = (s1 + s2)/2: the deviator of critical-state soil "
                      "mechanics, M = 2 sin(phi)" +
                          stress + ". q_half = (s1 - s2)/2 is written beside it."
                    : "q = (s1 - s2)/2, p' = (s1 + s2)/2: the 2D Mohr-circle radius and centre, "
                      "M = sin(phi)" +
                          stress + ". q_full = s1 - s2 is written beside it.";
}

namespace {

// A measurement circle over the sample (the membrane polygon through the membrane grains'
// centroids). One that sticks out of it is measured over the part inside: the outside is
// neither grain nor pore, so counted as void it inflated e (0.22 against 0.15 for a blue circle
// 8% outside at C's CI scale), and dividing the contact moments by the whole circle diluted p'
// and q by the same factor. Its area is the exact circle-polygon area, its solid the grain
// area inside the circle less the grain material outside the polygon (the membrane grains'
// outer halves), and the stress the same moments over that area.
CircleReading read_circle(const dem::Measurer& m, const DemState& st, double cx, double cy,
                          double radius) {
    const auto r = m.measure({cx, cy}, radius);
    CircleReading c;
    c.cx = cx;
    c.cy = cy;
    c.p = r.p_mean;
    c.q_half = r.q_half;
    c.q_full = r.q_full;
    c.packing_fraction = r.packing_fraction;
    c.void_ratio = r.void_ratio;
    c.bodies = r.bodies_inside;
    c.stress = r.stress;
    c.inside_assembly = disk_inside_polygon(st.membrane, cx, cy, radius);
    if (c.inside_assembly)
        return c;
    const double whole = std::numbers::pi * radius * radius;
    c.inside_fraction = disk_polygon_area(st.membrane, cx, cy, radius) / whole;
    if (!(c.inside_fraction > 0.05)) { // (almost) wholly outside: nothing to measure
        c.p = c.q_half = c.q_full = c.packing_fraction = c.void_ratio = NAN;
        c.stress.setConstant(NAN);
        return c;
    }
    std::vector<Disk> grains;
    const auto& C = st.sim->circles();
    for (size_t k = 0; k < C.size(); ++k)
        grains.push_back({C.position[k].x(), C.position[k].y(), C.radius[k]});
    const double region = c.inside_fraction * whole;
    const double solid = r.packing_fraction * whole -
                         grain_area_outside_polygon(st.membrane, cx, cy, radius, grains);
    c.packing_fraction = solid / region;
    c.void_ratio = (1 - c.packing_fraction) / c.packing_fraction;
    const double scale = whole / region;
    c.p *= scale;
    c.q_half *= scale;
    c.q_full *= scale;
    c.stress *= scale;
    return c;
}

void note(PaperResult& r, Log* log, const std::string& s) {
    r.notes.push_back(s);
    if (log)
        log->line("note: " + s);
}

} // namespace

std::vector<Point2> membrane_at(const std::vector<DemRow>& rows,
                                const std::vector<std::vector<Point2>>& polys, double t) {
    if (rows.empty())
        return {};
    size_t k = 0;
    while (k + 1 < rows.size() && rows[k + 1].time_s <= t)
        ++k;
    if (k + 1 >= rows.size() || t <= rows[k].time_s)
        return polys[k];
    const auto& a = polys[k];
    const auto& b = polys[k + 1];
    const double t0 = rows[k].time_s, t1 = rows[k + 1].time_s;
    if (a.size() != b.size() || !(t1 > t0))
        return (t - t0 < t1 - t) ? a : b;
    const double w = (t - t0) / (t1 - t0);
    std::vector<Point2> out(a.size());
    for (size_t i = 0; i < a.size(); ++i)
        out[i] = {a[i].x + w * (b[i].x - a[i].x), a[i].y + w * (b[i].y - a[i].y)};
    return out;
}

PaperResult analyse_run(const RunInputs& in, const PaperSettings& s, Log* log) {
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); // this (the calling) thread: errors are thrown
    PaperResult r;
    r.inputs = in;
    r.settings = s;
    // --- the states, u_y = 0 first ------------------------------------------------------------
    std::vector<std::filesystem::path> files;
    if (!in.sample.empty())
        files.push_back(in.sample);
    for (const auto& f : in.snapshots)
        files.push_back(f.path);
    r.d_mean_m = s.mean_diameter_m;
    if (!(r.d_mean_m > 0) && in.dem_figures.contains("mean_diameter_m"))
        r.d_mean_m = in.dem_figures["mean_diameter_m"].get<double>();
    if (in.dem_figures.contains("grains"))
        r.grains = in.dem_figures["grains"].get<size_t>();

    const double t0 = wall_seconds();
    const size_t n = files.size();
    r.dem.resize(n);
    r.membranes.resize(n);
    std::vector<PlateWall> plates(n);
    std::vector<std::string> errors(n);
    std::vector<double> lowest(n, 0);
    // Pass 1 (parallel): load, step once, keep geometry; the circles need the plate's place.
    std::vector<std::unique_ptr<DemState>> states(n);
    Progress prog("paper: DEM states", double(n), "states", log);
    int done = 0;
#pragma omp parallel for schedule(dynamic, 1)
    for (long k = 0; k < long(n); ++k) {
        try {
            std::unique_ptr<DemState> st;
            // HDF5 is not built thread-safe here: one reader at a time, compute in parallel.
#pragma omp critical(mush_hdf5)
            {
                try {
                    // h5::quiet() runs once per process; a thread-safe HDF5 keeps one error
                    // stack per thread, so silence this thread's too.
                    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
                    st = std::make_unique<DemState>(load_dem_state(files[size_t(k)]));
                } catch (const std::exception& e) {
                    errors[size_t(k)] = e.what();
                }
            }
            if (st) {
                lowest[size_t(k)] = lowest_circle_bottom(*st->sim);
                states[size_t(k)] = std::move(st);
            }
        } catch (const std::exception& e) {
            errors[size_t(k)] = e.what();
        }
#pragma omp critical(mush_progress)
        prog.update(double(++done));
    }
    prog.finish();
    for (size_t k = 0; k < n; ++k)
        if (!errors[k].empty())
            throw InputError("'" + files[k].string() + "': " + errors[k]);
    // The plate: footprint from the first state that has it; front at u_y = 0 from the sample
    // (mush-dem puts it at the lowest circle bottom) or from the timeseries.
    const DemState* with_plate = nullptr;
    for (const auto& st : states)
        if (st->plate.found) {
            with_plate = st.get();
            break;
        }
    if (!with_plate)
        throw InputError("'" + in.run_dir.string() +
                         "': no push plate (a prescribed wall facing +y) in any snapshot; is it a "
                         "shear run?");
    r.plate_x_left_m = with_plate->plate.x_left;
    r.plate_x_right_m = with_plate->plate.x_right;
    r.plate_speed_m_s = with_plate->plate.speed_m_s;
    if (!in.sample.empty())
        r.plate_y_start_m = lowest[0];
    else if (in.timeseries.has("time_s") && in.timeseries.has("plate_displacement_m"))
        r.plate_y_start_m =
            with_plate->plate.y_front -
            in.timeseries.interpolate("time_s", "plate_displacement_m", with_plate->time_s);
    else {
        r.plate_y_start_m = with_plate->plate.y_front;
        note(r, log, "no sample.h5 and no timeseries.csv: u_y = 0 is taken at the first snapshot");
    }
    if (!(r.d_mean_m > 0) && in.timeseries.has("plate_displacement_m") &&
        in.timeseries.has("plate_displacement_d")) {
        // The DEM's own d: the timeseries gives the plate travel in m and in d (a run still in
        // progress has no summary.json yet).
        const auto& um = in.timeseries.at("plate_displacement_m");
        const auto& ud = in.timeseries.at("plate_displacement_d");
        for (size_t k = um.size(); k-- > 0;)
            if (ud[k] > 0 && um[k] > 0) {
                r.d_mean_m = um[k] / ud[k];
                break;
            }
    }
    if (!(r.d_mean_m > 0)) {
        // Disk-equivalent diameter from each grain's mass and inertia (disk: I = m r^2 / 2).
        const auto& B = states[0]->sim->bodies();
        double sum = 0;
        int cnt = 0;
        for (size_t b = 0; b < B.size(); ++b)
            if (B.group[b] == dem::BodyGroup::Grain && B.mass[b] > 0) {
                sum += 2 * std::sqrt(2 * B.inertia[b] / B.mass[b]);
                ++cnt;
            }
        r.d_mean_m = cnt ? sum / cnt : 0;
        note(r, log,
             "dem/summary.json has no mean_diameter_m: d from the grains' inertia (" +
                 std::to_string(r.d_mean_m) + " m)");
    }
    if (!(r.d_mean_m > 0))
        throw InputError("cannot tell the mean grain diameter d; give --mean_diameter");
    r.force_balance = force_balance(in.timeseries, r.d_mean_m);
    if (r.grains == 0)
        r.grains = states[0]->sim->bodies().size(); // the DEM counts membrane grains too
    // A sample written at the end of a generation may carry the generation's clock.
    if (!in.sample.empty() && n > 1 && states[0]->time_s > states[1]->time_s) {
        note(r, log,
             "sample.h5 time " + std::to_string(states[0]->time_s) +
                 " s is after the first snapshot's: u_y = 0 placed at t = 0");
        states[0]->time_s = 0;
    }
    const double R = 0.5 * s.circle_diameter_d * r.d_mean_m;
    const double gap = s.gap_d * r.d_mean_m;
    // Pass 2 (parallel): areas, circles, plate stress. As in pass 1, an error is kept per
    // state and thrown after the loop: an exception may not leave an OpenMP region (it would
    // end the program without its message), and the first state's error in file order is the
    // one reported whatever the thread count.
#pragma omp parallel for schedule(dynamic, 1)
    for (long k = 0; k < long(n); ++k)
        try {
            DemState& st = *states[size_t(k)];
            DemRow row;
            row.file = files[size_t(k)].string();
            row.step = st.step;
            row.time_s = st.time_s;
            row.has_plate = st.plate.found;
            row.plate_y_front_m = st.plate.found ? st.plate.y_front : r.plate_y_start_m;
            row.u_y_m = row.plate_y_front_m - r.plate_y_start_m;
            row.u_over_d = row.u_y_m / r.d_mean_m;
            row.plate_stress_N_m = plate_normal_stress(*st.sim, st.plate);
            row.area = assembly_area(st.membrane, {r.plate_x_left_m, r.plate_x_right_m,
                                                   r.plate_y_start_m, row.plate_y_front_m});
            const dem::Measurer m(*st.sim);
            const double front = s.circles_follow_plate ? row.plate_y_front_m : r.plate_y_start_m;
            const double cy = front + gap + R;
            row.black = read_circle(m, st, 0.5 * (r.plate_x_left_m + r.plate_x_right_m), cy, R);
            row.blue = read_circle(m, st, r.plate_x_right_m, cy, R);
            row.contacts = st.sim->contacts().size();
            r.membranes[size_t(k)] = st.membrane;
            r.dem[size_t(k)] = row;
            states[size_t(k)].reset(); // frees the simulation
        } catch (const std::exception& e) {
            errors[size_t(k)] = e.what();
        }
    for (size_t k = 0; k < n; ++k)
        if (!errors[k].empty())
            throw InputError("'" + files[k].string() + "': " + errors[k]);
    r.area_initial_m2 = r.dem[0].area.area();
    for (auto& row : r.dem)
        row.eps_vol = volumetric_strain(row.area.area(), r.area_initial_m2);
    if (in.sample.empty())
        note(r, log, "no sample.h5: A (Eq. 12) is the first snapshot's area");
    for (const bool black : {true, false}) {
        size_t out = 0;
        double least = 1;
        for (const auto& row : r.dem) {
            const CircleReading& c = black ? row.black : row.blue;
            out += !c.inside_assembly;
            least = std::min(least, c.inside_fraction);
        }
        if (out) {
            char b[64];
            std::snprintf(b, sizeof b, "%.3f", least);
            note(r, log,
                 std::string("the ") + (black ? "black" : "blue") +
                     " measurement circle sticks out of the membrane polygon in " +
                     std::to_string(out) + " of " + std::to_string(r.dem.size()) +
                     " states (at least " + b +
                     " of it inside): its e and stresses are of the part inside");
        }
    }
    r.wall_s_dem = wall_seconds() - t0;

    // --- critical state fits on the late part (both circles) ---------------------------------
    const double u_end = r.dem.back().u_y_m;
    std::vector<double> p, qh, qf, e;
    std::vector<double> p_circle[2], q_circle[2]; // black, blue; the headline convention
    for (const auto& row : r.dem)
        if (row.u_y_m >= s.steady_from_fraction * u_end && u_end > 0)
            for (int k = 0; k < 2; ++k) {
                const CircleReading* c = k == 0 ? &row.black : &row.blue;
                if (c->bodies > 0 && std::isfinite(c->p) && std::isfinite(c->void_ratio)) {
                    p.push_back(c->p);
                    qh.push_back(c->q_half);
                    qf.push_back(c->q_full);
                    e.push_back(c->void_ratio);
                    p_circle[k].push_back(c->p);
                    q_circle[k].push_back(c->q(s.q_deviator));
                }
            }
    // Each fit on its own: a circle with no grains in the late window loses its own M only,
    // not the pooled one or the other circle's.
    const auto fit_or_note = [&](const char* what, const std::vector<double>& pp,
                                 const std::vector<double>& qq,
                                 std::optional<ThroughOriginFit>& into) {
        try {
            into = fit_stress_ratio(pp, qq);
        } catch (const InputError& ex) {
            note(r, log, std::string(what) + " not fitted: " + ex.what());
        }
    };
    fit_or_note("M (pooled, q half)", p, qh, r.M_half);
    fit_or_note("M (pooled, q full)", p, qf, r.M_full);
    fit_or_note("M (black circle)", p_circle[0], q_circle[0], r.M_black);
    fit_or_note("M (blue circle)", p_circle[1], q_circle[1], r.M_blue);
    try {
        r.csl = fit_critical_state_line(p, e);
    } catch (const InputError& ex) {
        note(r, log, std::string("e - ln p' line of this run not fitted: ") + ex.what());
    }

    // --- the liquid --------------------------------------------------------------------------
    if (!in.has_liquid()) {
        note(r, log,
             "DEM-only run (no lbm/fields_*.h5): liquid pressure (Fig. 13c, 11) and "
             "liquid speed (Fig. 12) skipped");
        return r;
    }
    const double t1 = wall_seconds();
    const bool have_ts = in.timeseries.has("time_s") && in.timeseries.has("plate_displacement_m");
    r.liquid.resize(in.fields.size());
    std::vector<std::string> ferr(in.fields.size());
#pragma omp parallel for schedule(dynamic, 1)
    for (long k = 0; k < long(in.fields.size()); ++k) {
        LiquidField f;
        bool ok = false;
#pragma omp critical(mush_hdf5)
        {
            try {
                H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
                f = read_liquid_field(in.fields[size_t(k)].path, in.lattice_origin_x,
                                      in.lattice_origin_y);
                ok = true;
            } catch (const std::exception& ex) {
                ferr[size_t(k)] = ex.what();
            }
        }
        if (!ok)
            continue;
        LiquidRow L;
        L.file = in.fields[size_t(k)].path.filename().string();
        L.step = f.step;
        L.time_s = f.time_s;
        if (have_ts) {
            // Before the series' first row (a field at t = 0) the plate was where the first row
            // has it less its travel at its speed since, and not below its placing (a hold at
            // the start keeps it there): holding the first row's value put 0.01 d on the field
            // at rest.
            const auto& ts_t = in.timeseries.at("time_s");
            const double t1 = ts_t.empty() ? 0.0 : ts_t.front();
            if (!ts_t.empty() && f.time_s < t1 && r.plate_speed_m_s > 0)
                L.u_y_m = std::max(0.0, in.timeseries.at("plate_displacement_m").front() -
                                            r.plate_speed_m_s * (t1 - f.time_s));
            else
                L.u_y_m = in.timeseries.interpolate("time_s", "plate_displacement_m", f.time_s);
        } else {
            // From the snapshots' plate positions.
            const auto& D = r.dem;
            size_t j = 0;
            while (j + 1 < D.size() && D[j + 1].time_s <= f.time_s)
                ++j;
            L.u_y_m = D[j].u_y_m;
        }
        L.u_over_d = L.u_y_m / r.d_mean_m;
        const auto poly = membrane_at(r.dem, r.membranes, f.time_s);
        const auto mp = mean_pressure_change(f, poly);
        L.mean_dp_Pa = mp.mean_Pa;
        L.nodes = mp.nodes;
        const auto mask = polygon_mask(f, poly);
        L.min_dp_Pa = std::numeric_limits<double>::infinity();
        L.max_dp_Pa = -std::numeric_limits<double>::infinity();
        for (size_t q = 0; q < mask.size(); ++q)
            if (mask[q] && exchange::carries_liquid(f.node_kind[q])) {
                L.min_dp_Pa = std::min(L.min_dp_Pa, f.pressure_change[q]);
                L.max_dp_Pa = std::max(L.max_dp_Pa, f.pressure_change[q]);
            }
        if (L.nodes == 0) // no liquid inside: no extremes (NaN, as the mean), not +-inf
            L.min_dp_Pa = L.max_dp_Pa = std::numeric_limits<double>::quiet_NaN();
        r.liquid[size_t(k)] = L;
    }
    for (size_t k = 0; k < ferr.size(); ++k)
        if (!ferr[k].empty())
            throw InputError("'" + in.fields[k].path.string() + "': " + ferr[k]);
    r.wall_s_liquid = wall_seconds() - t1;
    return r;
}

} // namespace mush::analysis::paper
