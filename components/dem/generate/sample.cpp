#include "generate/sample.hpp"

#include "common/error.hpp"
#include "generate/ellipse_template.hpp"
#include "measure/measurement_circle.hpp"
#include "walls/servo.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <numeric>
#include <random>

namespace mush::dem {

namespace {

std::vector<Ellipse> sample_ellipses(const SampleSpec& s, std::mt19937_64& rng) {
    if (!s.ellipse_csv.empty())
        return read_ellipse_csv(s.ellipse_csv);
    // Equivalent diameters from a triangular distribution on [d_min, d_max] whose mode makes the
    // mean the measured mean size; aspect ratios uniform.
    const double a = s.min_diameter, b = s.max_diameter;
    const double c = std::clamp(3 * s.mean_diameter - a - b, a, b);
    std::uniform_real_distribution<double> U(0, 1);
    std::vector<Ellipse> out;
    for (int k = 0; k < s.measured_grains; ++k) {
        const double u = U(rng);
        const double F = (c - a) / (b - a);
        const double d = u < F ? a + std::sqrt(u * (b - a) * (c - a))
                               : b - std::sqrt((1 - u) * (b - a) * (b - c));
        const double ar = s.aspect_min + (s.aspect_max - s.aspect_min) * U(rng);
        out.push_back({d * std::sqrt(ar), d / std::sqrt(ar)});
    }
    return out;
}

} // namespace

double mean_grain_contact_force(const Simulation& sim) {
    double sum = 0;
    int n = 0;
    const auto& C = sim.circles();
    const auto& B = sim.bodies();
    for (const auto& c : sim.contacts()) {
        if (c.circle_i < 0 || c.bonded)
            continue;
        if (B.group[size_t(C.body[size_t(c.circle_i)])] == BodyGroup::Membrane ||
            B.group[size_t(C.body[size_t(c.circle_j)])] == BodyGroup::Membrane)
            continue;
        sum += c.force_on_j.norm();
        ++n;
    }
    return n ? sum / n : 0.0;
}

namespace {
// The speed below which `fraction` of the bodies move (1: the fastest body's).
double speed_quantile(const Simulation& sim, double fraction) {
    const auto& v = sim.bodies().velocity;
    if (v.empty())
        return 0.0;
    std::vector<double> s2(v.size());
    for (size_t b = 0; b < v.size(); ++b)
        s2[b] = v[b].squaredNorm();
    const auto k = std::min(v.size() - 1,
                            static_cast<size_t>(std::ceil(fraction * double(v.size()))) - 1);
    std::nth_element(s2.begin(), s2.begin() + static_cast<std::ptrdiff_t>(k), s2.end());
    return std::sqrt(s2[k]);
}
} // namespace

Simulation compress_sample(const SampleSpec& s, GenerationReport& rep,
                           const std::function<void(const Simulation&, int64_t, int64_t)>& progress) {
    std::mt19937_64 rng(s.seed);
    std::uniform_real_distribution<double> U(0, 1);
    // --- templates ---
    const auto measured = sample_ellipses(s, rng);
    const auto ellipses = group_into_templates(measured, std::min<int>(s.templates, int(measured.size())));
    std::vector<TwoCircleTemplate> templates;
    double area_sum = 0;
    for (const auto& e : ellipses) {
        templates.push_back(fit_two_circles(e));
        area_sum += templates.back().union_area;
        rep.max_template_shape_error =
            std::max(rep.max_template_shape_error, templates.back().shape_error);
        rep.mean_template_area_error +=
            std::fabs(templates.back().union_area / templates.back().ellipse_area - 1) /
            double(ellipses.size());
    }
    rep.mean_template_area = area_sum / double(templates.size());
    const double W = s.width * s.scale, H = s.height * s.scale;
    const double g = s.size_gradient;
    if (!(std::fabs(g) < 2))
        throw InputError("sample.size_gradient = " + std::to_string(g) +
                         ": the smallest grain would have no size; expected |g| < 2");
    // Grains scaled by f(u) = 1 + g (u - 1/2) at the relative position u = x/BW, placed with a
    // number density ~ 1/f^2 so that every column of the box holds the same solid area (a
    // uniform density sweeps the large grains' side past what random placement can fill). Over
    // the grains the mean of f^2 is then 1 / int_0^1 f^-2 du = 1 - g^2/4.
    const double area_factor = 1 - g * g / 4;
    const double f_left = 1 - g / 2, f_right = 1 + g / 2;
    auto column_of = [&](double uniform) { // inverse CDF of the density ~ 1/f^2
        if (g == 0)
            return uniform;
        const double f = 1 / (1 / f_left - uniform * (1 / f_left - 1 / f_right));
        return std::clamp((f - 1) / g + 0.5, 0.0, 1.0);
    };
    const int n =
        int(std::lround(s.target_packing * W * H / (rep.mean_template_area * area_factor)));
    if (n < 10)
        throw InputError("sample too small: " + std::to_string(n) + " grains (raise scale)");

    // --- random placement without overlap in the enlarged box ---
    const double grow = std::sqrt(s.target_packing / s.initial_packing);
    double BW = W * grow, BH = H * grow;
    double r_max = 0;
    for (const auto& t : templates)
        r_max = std::max(r_max, (t.radius + t.half_separation) * (1 + 0.5 * std::fabs(g)));
    const double cell = 2 * r_max;
    int gx = int(BW / cell) + 1, gy = int(BH / cell) + 1;
    std::vector<std::vector<CircleShape>> grid(size_t(gx * gy));
    struct Placed {
        std::vector<CircleShape> circles;
        Vec2 c;
    };
    std::vector<Placed> placed;
    auto file = [&](const CircleShape& m) {
        const int mx = std::clamp(int(m.center.x() / cell), 0, gx - 1);
        const int my = std::clamp(int(m.center.y() / cell), 0, gy - 1);
        grid[size_t(my * gx + mx)].push_back(m);
    };
    // Random sequential placement jams near a packing of ~0.5, sooner in a small box whose walls
    // exclude a band one grain wide: when a grain finds no room, every placed grain moves out
    // with the box by 2% (its centroid's distance to the origin grows by 2%, its circles keep
    // their shape) and the grain tries again. Two clumps' circles move apart by 2% of their
    // centroids' separation along it; only where that runs against the circles' own contact
    // normal (elongated clumps side by side) can they come to overlap, by at most 2% of the
    // centroid distance (a grain length), which the linear generation contacts push apart. The
    // compression removes the difference; seeds that never jam draw as before.
    auto grow_box = [&] {
        constexpr double factor = 1.02;
        BW *= factor;
        BH *= factor;
        gx = int(BW / cell) + 1;
        gy = int(BH / cell) + 1;
        grid.assign(size_t(gx * gy), {});
        for (auto& p : placed) {
            const Vec2 shift = p.c * (factor - 1);
            p.c += shift;
            for (auto& m : p.circles) {
                m.center += shift;
                file(m);
            }
        }
        ++rep.placement_box_growths;
    };
    std::uniform_int_distribution<size_t> pick(0, templates.size() - 1);
    for (int k = 0; k < n; ++k) {
        const auto& t0 = templates[pick(rng)];
        // With a gradient the grain's column (and so its size) is drawn once and only its height
        // and angle are retried: redrawing the column at every failed try would favour the
        // columns with room, those of the small grains. Without one the draws are those of the code
        // before the gradient existed (same seeds, same packs).
        const double column = g != 0 ? column_of(U(rng)) : 0.0;
        bool ok = false;
        for (int attempt = 0; attempt < 20000 && !ok; ++attempt) {
            const double ux = g == 0 ? U(rng) : attempt < 10000 ? column : column_of(U(rng));
            TwoCircleTemplate t = t0;
            if (g != 0) {
                const double f = 1 + g * (ux - 0.5);
                t.radius *= f;
                t.half_separation *= f;
            }
            const double ext = t.radius + t.half_separation;
            const Vec2 c{ext + (BW - 2 * ext) * ux, ext + (BH - 2 * ext) * U(rng)};
            const auto cs = t.circles(c, 2 * std::numbers::pi * U(rng));
            const int cx = int(c.x() / cell), cy = int(c.y() / cell);
            ok = true;
            for (int y = std::max(0, cy - 1); y <= std::min(gy - 1, cy + 1) && ok; ++y)
                for (int x = std::max(0, cx - 1); x <= std::min(gx - 1, cx + 1) && ok; ++x)
                    for (const auto& o : grid[size_t(y * gx + x)])
                        for (const auto& m : cs)
                            if ((o.center - m.center).norm() < o.radius + m.radius) {
                                ok = false;
                                break;
                            }
            if (ok) {
                for (const auto& m : cs)
                    file(m);
                placed.push_back({cs, c});
            }
        }
        if (!ok) {
            if (rep.placement_box_growths >= 20) // 1.02^20: 1.49x wider and higher
                throw RuntimeFailure("random placement failed at grain " + std::to_string(k) +
                                     " of " + std::to_string(n) + " after " +
                                     std::to_string(rep.placement_box_growths) +
                                     " box growths; lower generate.initial_packing");
            grow_box();
            --k; // the same grain again (its template and column are drawn anew)
        }
    }
    // Sorted for locality: row-major order of cells one grain wide.
    std::sort(placed.begin(), placed.end(), [&](const Placed& a, const Placed& b) {
        const int ay = int(a.c.y() / cell), by = int(b.c.y() / cell);
        return ay != by ? ay < by : a.c.x() < b.c.x();
    });

    // --- generation stage: linear contacts, servo walls ---
    Parameters gen;
    gen.thickness = s.shear.thickness;
    gen.contact.plastic = false;
    gen.contact.kn_elastic = gen.contact.kn_membrane = gen.contact.kn_wall = s.kn_generation;
    gen.contact.kappa = s.shear.contact.kappa;
    gen.contact.friction = s.friction_generation;
    gen.contact.wall_friction = 0;
    gen.contact.rolling = s.rolling_generation;
    gen.contact.wall_rolling = 0;
    gen.local_damping = s.damping_generation;
    gen.dt_safety = s.dt_safety;
    Simulation sim(gen);
    for (const auto& p : placed)
        sim.add_body(p.circles, s.density);
    // Walls: 0 bottom, 1 right, 2 top, 3 left, each long enough to cover the corners.
    const Vec2 in[4] = {{0, 1}, {-1, 0}, {0, -1}, {1, 0}};
    const double e = 0.5 * std::max(BW, BH);
    const Vec2 a[4] = {{-e, 0}, {BW, -e}, {BW + e, BH}, {0, BH + e}};
    const Vec2 b[4] = {{BW + e, 0}, {BW, BH + e}, {-e, BH}, {0, -e}};
    const char* names[4] = {"bottom", "right", "top", "left"};
    for (int k = 0; k < 4; ++k) {
        Wall w;
        w.name = names[k];
        w.a = a[k];
        w.b = b[k];
        w.mode = WallMode::Servo;
        w.inward_normal = in[k];
        w.target_stress = s.target_stress;
        w.servo_max_speed = s.servo_max_speed;
        w.span_wall_a = (k % 2 == 0) ? 3 : 0;
        w.span_wall_b = (k % 2 == 0) ? 1 : 2;
        sim.add_wall(w);
    }
    const int chunk = 200;
    while (rep.steps < s.max_steps) {
        sim.advance(chunk);
        rep.steps += chunk;
        double smin = 1e300, smax = -1e300, wall_speed = 0;
        for (const auto& w : sim.walls()) {
            const double st = measured_stress(w, sim.walls());
            smin = std::min(smin, st);
            smax = std::max(smax, st);
            wall_speed = std::max(wall_speed, w.velocity.norm());
        }
        rep.wall_stress_min = smin;
        rep.wall_stress_max = smax;
        rep.max_speed = std::max(sim.max_speed(), wall_speed);
        rep.settle_speed = std::max(speed_quantile(sim, s.settle_fraction), wall_speed);
        if (progress)
            progress(sim, rep.steps, s.max_steps); // after the report's convergence figures
        if (smin > 0.99 * s.target_stress && smax < 1.01 * s.target_stress &&
            rep.settle_speed < s.settle_speed) {
            rep.settled = true;
            break;
        }
    }
    rep.box_width = (sim.walls()[1].center() - sim.walls()[3].center()).x();
    rep.box_height = (sim.walls()[2].center() - sim.walls()[0].center()).y();
    return sim;
}

void finish_sample(Simulation& sim, const SampleSpec& s, GenerationReport& rep) {
    std::mt19937_64 rng(s.seed + 1);
    std::uniform_real_distribution<double> U(0, 1);

    // --- membrane: the grains touching (or within a small gap of) a wall, ordered around ---
    const auto& C = sim.circles();
    const auto& B = sim.bodies();
    const double gap = s.membrane_gap * s.mean_diameter;
    std::vector<int32_t> surface;
    for (size_t bi = 0; bi < B.size(); ++bi) {
        bool near = false;
        for (int32_t c = B.circle_begin[bi]; c < B.circle_begin[bi + 1] && !near; ++c)
            for (const auto& w : sim.walls()) {
                const Vec2 d = C.position[size_t(c)] - w.a;
                const Vec2 u = (w.b - w.a).normalized();
                const double dist = std::fabs(cross(u, d));
                near = near || dist - C.radius[size_t(c)] < gap;
            }
        if (near)
            surface.push_back(int32_t(bi));
    }
    const Vec2 mid{0.5 * (sim.walls()[1].center().x() + sim.walls()[3].center().x()),
                   0.5 * (sim.walls()[0].center().y() + sim.walls()[2].center().y())};
    std::sort(surface.begin(), surface.end(), [&](int32_t x, int32_t y) {
        const Vec2 p = B.position[size_t(x)] - mid, q = B.position[size_t(y)] - mid;
        return std::atan2(p.y(), p.x()) < std::atan2(q.y(), q.x());
    });
    rep.membrane_grains = int(surface.size());

    // --- shear stage: delete walls (but a kept side wall), switch parameters, bond the membrane ---
    const Wall left_wall = sim.walls()[3], top_wall = sim.walls()[2];
    sim.remove_walls();
    auto keep_fixed = [&](Wall w, const char* name) {
        w.mode = WallMode::Prescribed;
        w.velocity = {0, 0};
        w.name = name;
        // Its span walls (for the servo's stress length) are gone.
        w.span_wall_a = w.span_wall_b = -1;
        sim.add_wall(w);
    };
    if (s.keep_left_wall)
        keep_fixed(left_wall, "left side wall");
    if (s.keep_top_wall)
        keep_fixed(top_wall, "top wall");
    for (auto& v : sim.mutable_bodies().velocity)
        v = {0, 0};
    for (auto& w : sim.mutable_bodies().angular_velocity)
        w = 0;
    sim.set_membrane(surface);
    Parameters shear = s.shear;
    shear.membrane_force = 0; // set below, once F_y is known
    sim.set_parameters(shear);
    sim.restore(0.0, 0, {}, {}); // generation history (shear springs at 1e4 N/m) is dropped
    for (size_t k = 0; k < sim.membrane_chain().size(); ++k) {
        const auto ba = size_t(sim.membrane_chain()[k]);
        const auto bb = size_t(sim.membrane_chain()[(k + 1) % sim.membrane_chain().size()]);
        int32_t best_a = -1, best_b = -1;
        double best = 1e300;
        for (int32_t ca = B.circle_begin[ba]; ca < B.circle_begin[ba + 1]; ++ca)
            for (int32_t cb = B.circle_begin[bb]; cb < B.circle_begin[bb + 1]; ++cb) {
                const double g = (C.position[size_t(ca)] - C.position[size_t(cb)]).norm() -
                                 C.radius[size_t(ca)] - C.radius[size_t(cb)];
                if (g < best) {
                    best = g;
                    best_a = ca;
                    best_b = cb;
                }
            }
        sim.add_bond(best_a, best_b);
    }
    rep.bonds = int(sim.bonds().size());
    // One force evaluation with the shear-stage law (elastic, no history) gives F_0 = k_n,e U_0;
    // from it U_y, F_y and F_N, then the shear-stage parameters and a pack at rest at t = 0.
    auto measure_f0_and_switch_to_shear = [&](bool reset_bonds) {
        Parameters probe = shear;
        probe.contact.plastic = false;
        probe.dt = 1e-30; // evaluate forces without moving anything measurable
        sim.set_parameters(probe);
        sim.step();
        rep.F0_measured = mean_grain_contact_force(sim);
        rep.F0 = s.initial_contact_force >= 0 ? s.initial_contact_force : rep.F0_measured;
        rep.U0 = rep.F0 / shear.contact.kn_elastic;
        rep.Uy = rep.U0 + s.yield_overlap_increment;
        rep.Fy = shear.contact.kn_elastic * rep.Uy;
        rep.FN = s.membrane_force_fraction * rep.Fy;
        shear.contact.yield_overlap = rep.Uy;
        shear.membrane_force = rep.FN;
        sim.set_parameters(shear);
        for (auto& v : sim.mutable_bodies().velocity)
            v = {0, 0};
        for (auto& w : sim.mutable_bodies().angular_velocity)
            w = 0;
        if (reset_bonds)
            for (auto& bd : sim.mutable_bonds())
                bd.normal_force = bd.shear_force = bd.moment = 0;
        sim.restore(0.0, 0, {}, {});
    };
    measure_f0_and_switch_to_shear(true);
    if (s.relax_steps > 0) {
        // Optional: settle again with the walls gone and the membrane holding the pack (the
        // order the paper describes), at the shear-stage stiffness with generation damping and
        // a critical-timestep step; then F_0, U_0, U_y and F_N are taken from the relaxed pack.
        Parameters relax = shear;
        relax.contact.plastic = false;
        relax.local_damping = s.damping_generation;
        relax.dt = 0;
        relax.dt_safety = s.dt_safety;
        sim.set_parameters(relax);
        int64_t k = 0;
        for (; k < s.relax_steps; k += 200) {
            sim.advance(200);
            if (speed_quantile(sim, s.settle_fraction) < s.settle_speed)
                break;
        }
        rep.relax_steps = k;
        measure_f0_and_switch_to_shear(false);
    }
    sim.advance(0); // circle positions and the neighbour list of the final state
    {
        // Contacts for the measurements: one more evaluation at a negligible step.
        Parameters probe = shear;
        probe.dt = 1e-30;
        sim.set_parameters(probe);
        sim.step();
        std::vector<PairState> installed;
        if (s.membrane_stress_free) {
            // The generated overlaps were made at 1e4 N/m; at k_n,mem they would push the
            // membrane's circles apart along the chain and off the pack with ~30 F_N, and the
            // sample would swell by 10-20% before the plate moved. The membrane is installed
            // where the pack is, carrying nothing.
            const auto& Bd = sim.bodies();
            const auto& Cd = sim.circles();
            auto on_membrane = [&](int32_t c) {
                return Bd.group[size_t(Cd.body[size_t(c)])] == BodyGroup::Membrane;
            };
            for (const auto& v : sim.contacts())
                if (!v.bonded && v.circle_j >= 0 && v.circle_i >= 0 &&
                    (on_membrane(v.circle_i) || on_membrane(v.circle_j))) {
                    PairState st;
                    st.pair = {std::min(v.circle_i, v.circle_j), std::max(v.circle_i, v.circle_j)};
                    st.normal.residual_overlap = v.overlap;
                    installed.push_back(st);
                }
            rep.membrane_contacts_installed = int(installed.size());
            sim.restore(0.0, 0, installed, {});
            sim.step(); // contacts for the measurements with the installed references
        }
        sim.set_parameters(shear);
        sim.restore(0.0, 0, installed, {});
        for (auto& v : sim.mutable_bodies().velocity)
            v = {0, 0};
        for (auto& w : sim.mutable_bodies().angular_velocity)
            w = 0;
    }

    // --- packing fraction from random measurement circles inside the compressed box ---
    // The circles' overlaps are subtracted through the contact list, which restore() above
    // emptied: measured on the sample itself no lens was subtracted (the list held only the
    // membrane's bonds) and the packing read 0.012-0.015 high (a review in session 21). A copy
    // takes one step to rebuild its contacts, at a timestep that moves nothing (the shear
    // stage's may be one the motion check refuses: that is the shear stage's to report, with
    // the sample written); the sample saved is not stepped.
    Simulation probe = sim;
    Parameters at_rest = probe.parameters();
    at_rest.dt = 1e-30;
    probe.set_parameters(at_rest);
    probe.step();
    const Measurer measurer(probe);
    const double x0 = mid.x() - 0.5 * rep.box_width, y0 = mid.y() - 0.5 * rep.box_height;
    const double D = std::min({s.measurement_diameter * s.mean_diameter, 0.9 * rep.box_width,
                               0.9 * rep.box_height});
    rep.measurement_diameter = D;
    double sum = 0, sum2 = 0;
    for (int k = 0; k < s.measurement_circles; ++k) {
        const Vec2 c{x0 + 0.5 * D + (rep.box_width - D) * U(rng),
                     y0 + 0.5 * D + (rep.box_height - D) * U(rng)};
        const double f = measurer.measure(c, 0.5 * D).packing_fraction;
        sum += f;
        sum2 += f * f;
    }
    const double nm = std::max(1, s.measurement_circles);
    rep.packing_fraction = sum / nm;
    rep.packing_fraction_std = std::sqrt(std::max(0.0, sum2 / nm - rep.packing_fraction * rep.packing_fraction));
    double solid = 0;
    for (size_t bi = 0; bi < B.size(); ++bi)
        solid += B.mass[bi] / (s.density * shear.thickness);
    rep.box_packing_fraction = solid / (rep.box_width * rep.box_height);
    rep.grains = int(B.size());
    rep.circles = int(C.size());
}

Simulation generate_sample(const SampleSpec& s, GenerationReport& rep,
                           const std::function<void(const Simulation&, int64_t, int64_t)>& progress) {
    Simulation sim = compress_sample(s, rep, progress);
    finish_sample(sim, s, rep);
    return sim;
}

} // namespace mush::dem
