#include "paper/paper_report.hpp"

#include "common/h5io.hpp"
#include "common/plot.hpp"
#include "common/xdmf.hpp"
#include "exchange/node_kind.hpp"
#include "paper/dem_state.hpp"
#include "paper/force_balance.hpp"
#include "paper/liquid_field.hpp"
#include "paper/plate_softening.hpp"
#include "profiles/grain_strain.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iomanip>
#include <limits>
#include <sstream>

namespace mush::analysis::paper {
namespace {

constexpr double nan_v = std::numeric_limits<double>::quiet_NaN();

nlohmann::json num(double v) {
    return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json();
}

void plot(RunDirectory& rd, const std::string& name, const std::string& body, int w = 900,
          int h = 600) {
    std::string why;
    if (!draw_plot(rd.path(), name, gnuplot_preamble(name, w, h) + body, &why))
        rd.log().line("plot " + name + " not drawn: " + why);
}

std::string fmt(double v) {
    std::ostringstream o;
    o << std::setprecision(10) << v;
    return o.str();
}

// A plate displacement in a plot title: 5.04, not the data files' 5.036800915.
std::string title_d(double u_over_d) {
    char b[32];
    std::snprintf(b, sizeof b, "%.2f", u_over_d);
    return b;
}

std::string label_of(double u_over_d) {
    char b[32];
    std::snprintf(b, sizeof b, "u%05.2fd", u_over_d);
    return b;
}

// Index of the row whose u/d is nearest `target` (rows sorted by time).
template <typename Row>
size_t nearest(const std::vector<Row>& rows, double target) {
    size_t best = 0;
    for (size_t k = 1; k < rows.size(); ++k)
        if (std::abs(rows[k].u_over_d - target) < std::abs(rows[best].u_over_d - target))
            best = k;
    return best;
}

void write_series(const PaperResult& r, RunDirectory& rd) {
    std::ostringstream d;
    d << "# paper analysis per DEM state; d = " << r.d_mean_m << " m; q_half = (s1-s2)/2, "
      << "q_full = s1-s2, p = (s1+s2)/2 (N/m); areas m^2; circles: centre m\n"
      << "# step time_s u_y_m u_over_d plate_stress_N_per_m polygon_area_m2 "
         "penetration_area_m2 area_m2 eps_vol black_cx black_cy black_p black_q_half "
         "black_q_full black_e black_f black_bodies blue_cx blue_cy blue_p blue_q_half "
         "blue_q_full blue_e blue_f blue_bodies contacts black_inside_fraction "
         "blue_inside_fraction\n";
    for (const auto& x : r.dem) {
        d << x.step << ' ' << fmt(x.time_s) << ' ' << fmt(x.u_y_m) << ' ' << fmt(x.u_over_d) << ' '
          << fmt(x.plate_stress_N_m) << ' ' << fmt(x.area.polygon) << ' ' << fmt(x.area.penetration)
          << ' ' << fmt(x.area.area()) << ' ' << fmt(x.eps_vol);
        for (const CircleReading* c : {&x.black, &x.blue})
            d << ' ' << fmt(c->cx) << ' ' << fmt(c->cy) << ' ' << fmt(c->p) << ' ' << fmt(c->q_half)
              << ' ' << fmt(c->q_full) << ' ' << fmt(c->void_ratio) << ' '
              << fmt(c->packing_fraction) << ' ' << c->bodies;
        d << ' ' << x.contacts << ' ' << fmt(x.black.inside_fraction) << ' '
          << fmt(x.blue.inside_fraction) << '\n';
    }
    rd.write_text("dem_series.dat", d.str());
    std::ostringstream p;
    p << "# u_over_d plate_stress_N_per_m (source: ";
    const auto& ts = r.inputs.timeseries;
    if (ts.has("plate_displacement_m") && ts.has("plate_stress_N_per_m")) {
        p << "dem/timeseries.csv)\n";
        const auto& u = ts.at("plate_displacement_m");
        const auto& s = ts.at("plate_stress_N_per_m");
        for (size_t k = 0; k < u.size(); ++k)
            p << fmt(u[k] / r.d_mean_m) << ' ' << fmt(s[k] == 0 ? 0.0 : s[k]) << '\n';
    } else {
        p << "snapshots)\n";
        for (const auto& x : r.dem)
            p << fmt(x.u_over_d) << ' ' << fmt(x.plate_stress_N_m) << '\n';
    }
    rd.write_text("plate_stress.dat", p.str());
    if (const auto& fb = r.force_balance) {
        std::ostringstream f;
        f << "# y-forces on the grains at the DEM's thickness, 0.5 d means (N): what holds the "
             "sample against the plate\n# u_over_d plate_N membrane_N other_walls_N liquid_N "
             "sum_N\n";
        for (size_t k = 0; k < fb->u_over_d.size(); ++k)
            f << fmt(fb->u_over_d[k]) << ' ' << fmt(fb->plate_N[k]) << ' '
              << fmt(fb->membrane_N[k]) << ' ' << fmt(fb->walls_N[k]) << ' '
              << fmt(fb->liquid_N[k]) << ' '
              << fmt(fb->plate_N[k] + fb->membrane_N[k] + fb->walls_N[k] + fb->liquid_N[k])
              << '\n';
        rd.write_text("force_balance.dat", f.str());
    }
    if (!r.liquid.empty()) {
        std::ostringstream l;
        l << "# step time_s u_y_m u_over_d mean_dp_Pa nodes min_dp_Pa max_dp_Pa\n";
        for (const auto& x : r.liquid)
            l << x.step << ' ' << fmt(x.time_s) << ' ' << fmt(x.u_y_m) << ' ' << fmt(x.u_over_d)
              << ' ' << fmt(x.mean_dp_Pa) << ' ' << x.nodes << ' ' << fmt(x.min_dp_Pa) << ' '
              << fmt(x.max_dp_Pa) << '\n';
        rd.write_text("liquid_series.dat", l.str());
    }
}

void series_plots(const PaperResult& r, RunDirectory& rd) {
    plot(rd, "fig13a_plate_stress",
         "set xlabel 'push-plate displacement u_y / d'\nset ylabel 'push-plate normal stress "
         "[N/m]'\nplot 'plate_stress.dat' u 1:2 w l lw 2 t 'timeseries', 'dem_series.dat' u "
         "4:5 w p pt 7 t 'snapshots (grain-plate contacts)'\n");
    if (r.force_balance)
        plot(rd, "fig13a_force_balance",
             "set xlabel 'push-plate displacement u_y / d'\nset ylabel 'y-force on the grains "
             "[N]'\nset key outside bottom center horizontal\nplot 'force_balance.dat' u 1:2 w lp "
             "pt 7 lw 2 t 'plate', '' u 1:(-$3) w lp pt 5 lw 2 t '-membrane (F_N)', '' u "
             "1:(-$5) w lp pt 9 lw 2 t '-liquid', '' u 1:(-$4) w lp pt 11 lw 2 t '-other walls (side, top)', "
             "'' u 1:6 w l lw 1 dt 2 t 'sum'\n");
    plot(rd, "fig13b_volumetric_strain",
         "set xlabel 'u_y / d'\nset ylabel '{/Symbol e}_{vol} = ln(A_{def}/A)'\nplot "
         "'dem_series.dat' u 4:9 w lp pt 7 lw 2 t 'membrane polygon - plate penetration'\n");
    if (!r.liquid.empty())
        plot(rd, "fig13c_mean_dp",
             "set xlabel 'u_y / d'\nset ylabel 'mean liquid pressure change [Pa]'\nplot "
             "'liquid_series.dat' u 4:5 w lp pt 7 lw 2 t 'Eq. 13, nodes inside the membrane'\n");
    const bool dev = r.settings.q_deviator;
    const std::string M = r.M() ? fmt(r.M()->slope) : "0";
    char M3[32];
    std::snprintf(M3, sizeof M3, "%.3f", r.M() ? r.M()->slope : 0.0);
    plot(rd, "fig13ef_q_p",
         std::string("set xlabel \"p' [N/m]\"\nset ylabel '") +
             (dev ? "q = s_1 - s_2" : "q = (s_1 - s_2)/2") +
             " [N/m]'\nset key left top\nplot 'dem_series.dat' u " + (dev ? "12:14" : "12:13") +
             " w lp pt 7 lc rgb 'black' t 'black circle', '' u " + (dev ? "20:22" : "20:21") +
             " w lp pt 7 lc rgb 'blue' t 'blue circle', x*" + M +
             " w l dt 2 lc rgb 'red' t 'fit M = " + std::string(M3) + "', x*" +
             (dev ? "0.428" : "0.214") +
             " w l dt 3 lc rgb 'gray40' t 'paper M = 0.428 (q = s_1 - s_2)'\n");
    plot(rd, "fig13gh_e_u",
         "set xlabel 'u_y / d'\nset ylabel 'void ratio e'\nplot 'dem_series.dat' u 4:15 w lp "
         "pt 7 lc rgb 'black' t 'black circle', '' u 4:23 w lp pt 7 lc rgb 'blue' t 'blue "
         "circle'\n");
    std::string csl;
    if (r.csl)
        csl = ", " + fmt(r.csl->gamma) + " - " + fmt(r.csl->lambda) +
              "*log(x) w l dt 2 lc rgb 'red' t 'late-part fit'";
    double p_lo = HUGE_VAL, p_hi = 0;
    for (const auto& x : r.dem)
        for (const CircleReading* c : {&x.black, &x.blue})
            if (c->p > 0 && std::isfinite(c->p)) {
                p_lo = std::min(p_lo, c->p);
                p_hi = std::max(p_hi, c->p);
            }
    plot(rd, "fig13ij_e_logp",
         gnuplot_log_x_axis(p_lo, p_hi) +
             "set key outside right top\nset xlabel \"p' [N/m]\"\nset ylabel 'void ratio "
             "e'\nplot "
             "'dem_series.dat' u 12:15 w lp pt 7 lc rgb 'black' t 'black circle', '' u 20:23 w lp "
             "pt 7 lc rgb 'blue' t 'blue circle', '' every ::0::0 u 12:15 w p pt 9 ps 2 lc rgb "
             "'black' t 'initial', '' every ::0::0 u 20:23 w p pt 9 ps 2 lc rgb 'blue' notitle" +
             csl + "\n");
}

// Grain-scale maps of one DEM state against the u_y = 0 reference.
void grain_maps(const PaperResult& r, RunDirectory& rd, h5::Handle& h5f, size_t row,
                const DemState& ref, const std::string& tag, xdmf::Collection& grains_x,
                xdmf::Collection& tri_x, xdmf::Collection& chains_x) {
    const DemState cur = load_dem_state(r.dem[row].file);
    const double d = r.d_mean_m;
    const double mm = 1e3;
    const auto& P0 = ref.body_position;
    const auto& P1 = cur.body_position;
    h5::Handle g = h5::open_or_create_group(h5f, "grains/" + tag);
    h5::attr(g, "u_over_d", r.dem[row].u_over_d);
    h5::attr(g, "time", r.dem[row].time_s);
    const size_t nb = P1.size();
    std::vector<double> pos(2 * nb), disp(2 * nb, nan_v), reach(nb);
    for (size_t b = 0; b < nb; ++b) {
        pos[2 * b] = P1[b].x;
        pos[2 * b + 1] = P1[b].y;
        reach[b] = cur.body_radius[b];
    }
    const bool same = P0.size() == nb;
    if (same)
        for (size_t b = 0; b < nb; ++b) {
            disp[2 * b] = P1[b].x - P0[b].x;
            disp[2 * b + 1] = P1[b].y - P0[b].y;
        }
    h5::write(g, "position", pos, {nb, 2}, "m");
    h5::write(g, "displacement", disp, {nb, 2}, "m");
    h5::write(g, "reach_radius", reach, {nb}, "m");
    const std::string f = "paper_fields.h5:/grains/" + tag;
    xdmf::PointSet ps;
    ps.time = r.dem[row].time_s;
    ps.n = nb;
    ps.xy_ref = f + "/position";
    ps.attributes.push_back({"displacement", f + "/displacement", {nb, 2}, true});
    ps.attributes.push_back({"reach_radius", f + "/reach_radius", {nb}});
    grains_x.add(ps);
    // Displacement map.
    {
        std::ostringstream o;
        o << "# x_mm y_mm ux_over_d uy_over_d |u|/d (reference: u_y = 0 state)\n";
        for (size_t b = 0; b < nb && same; ++b)
            o << fmt(P0[b].x * mm) << ' ' << fmt(P0[b].y * mm) << ' ' << fmt(disp[2 * b] / d) << ' '
              << fmt(disp[2 * b + 1] / d) << ' '
              << fmt(std::hypot(disp[2 * b], disp[2 * b + 1]) / d) << '\n';
        rd.write_text("grain_displacement_" + tag + ".dat", o.str());
        plot(rd, "grain_displacement_" + tag,
             "set size ratio -1\nset xlabel 'x [mm]'\nset ylabel 'y [mm]'\nset cblabel '|u| / "
             "d'\nset palette rgb 33,13,10\nset title 'grain displacement since u_y = 0, at "
             "u_y = " +
                 title_d(r.dem[row].u_over_d) +
                 " d (arrows to scale)'\nplot "
                 "'grain_displacement_" +
                 tag + ".dat' u 1:2:($3*" + fmt(d * mm) + "):($4*" + fmt(d * mm) +
                 "):5 w vectors lc palette notitle\n",
             800, 800);
    }
    // Triangulated volumetric strain of grain centres (components/analysis/profiles).
    if (same) {
        GrainState a, b;
        for (size_t k = 0; k < nb; ++k) {
            a.x.push_back(P0[k].x);
            a.y.push_back(P0[k].y);
            a.r.push_back(ref.body_radius[k]);
            b.x.push_back(P1[k].x);
            b.y.push_back(P1[k].y);
            b.r.push_back(cur.body_radius[k]);
        }
        const auto tris = grain_triangle_strains(a, b, 1.5);
        const size_t nt = tris.size();
        std::vector<double> c(2 * nt), vol(nt), exx(nt), eyy(nt), exy(nt);
        std::ostringstream o;
        o << "# x_mm y_mm area_strain exx eyy exy (reference centroid of each triangle)\n";
        for (size_t k = 0; k < nt; ++k) {
            const auto& t = tris[k];
            // Current centroid for the point set (ParaView shows the deformed state).
            c[2 * k] = (P1[size_t(t.grains[0])].x + P1[size_t(t.grains[1])].x +
                        P1[size_t(t.grains[2])].x) /
                       3;
            c[2 * k + 1] = (P1[size_t(t.grains[0])].y + P1[size_t(t.grains[1])].y +
                            P1[size_t(t.grains[2])].y) /
                           3;
            vol[k] = t.area_strain;
            exx[k] = t.exx;
            eyy[k] = t.eyy;
            exy[k] = t.exy;
            o << fmt(t.cx * mm) << ' ' << fmt(t.cy * mm) << ' ' << fmt(t.area_strain) << ' '
              << fmt(t.exx) << ' ' << fmt(t.eyy) << ' ' << fmt(t.exy) << '\n';
        }
        h5::write(g, "triangle_centroid", c, {nt, 2}, "m");
        h5::write(g, "area_strain", vol, {nt}, "1");
        h5::write(g, "exx", exx, {nt}, "1");
        h5::write(g, "eyy", eyy, {nt}, "1");
        h5::write(g, "exy", exy, {nt}, "1");
        xdmf::PointSet ts;
        ts.time = r.dem[row].time_s;
        ts.n = nt;
        ts.xy_ref = f + "/triangle_centroid";
        for (const char* nm : {"area_strain", "exx", "eyy", "exy"})
            ts.attributes.push_back({nm, f + "/" + nm, {nt}});
        tri_x.add(ts);
        rd.write_text("grain_strain_" + tag + ".dat", o.str());
        plot(rd, "grain_strain_" + tag,
             "set size ratio -1\nset xlabel 'x [mm]'\nset ylabel 'y [mm]'\nset cblabel "
             "'{/Symbol e}_{xx} + {/Symbol e}_{yy} (det F - 1)'\nset palette defined (-1 'blue', 0 "
             "'white', 1 'red')\nset cbrange [-0.1:0.1]\nset title 'volumetric strain from "
             "triangulated grain centres, u_y = " +
                 title_d(r.dem[row].u_over_d) + " d'\nplot 'grain_strain_" + tag +
                 ".dat' u 1:2:3 w p pt 7 ps 0.6 lc palette notitle\n",
             800, 800);
        // Coarse-grained: in cells of 2 d x 2 d (reference frame), the area change of the
        // triangles over their reference area (sum A eps / sum A): grain-scale rearrangement
        // averages out, the zones of Figs. 7-10 remain.
        const double cell = 2 * d;
        double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
        for (const auto& t : tris) {
            x0 = std::min(x0, t.cx);
            y0 = std::min(y0, t.cy);
            x1 = std::max(x1, t.cx);
            y1 = std::max(y1, t.cy);
        }
        if (nt > 0) {
            const size_t gx = size_t((x1 - x0) / cell) + 1, gy = size_t((y1 - y0) / cell) + 1;
            std::vector<double> wa(gx * gy, 0), we(gx * gy, 0);
            for (const auto& t : tris) {
                const size_t k = size_t((t.cy - y0) / cell) * gx + size_t((t.cx - x0) / cell);
                wa[k] += t.area;
                we[k] += t.area * t.area_strain;
            }
            std::ostringstream gs;
            gs << "# x_mm y_mm area_strain (cell " << fmt(cell) << " m, reference frame)\n";
            for (size_t j = 0; j < gy; ++j) {
                for (size_t i = 0; i < gx; ++i) {
                    const size_t k = j * gx + i;
                    gs << fmt((x0 + (double(i) + 0.5) * cell) * mm) << ' '
                       << fmt((y0 + (double(j) + 0.5) * cell) * mm) << ' '
                       << (wa[k] > 0 ? fmt(we[k] / wa[k]) : std::string("NaN")) << '\n';
                }
                gs << '\n';
            }
            rd.write_text("grain_strain_cells_" + tag + ".dat", gs.str());
            plot(rd, "grain_strain_cells_" + tag,
                 "set size ratio -1\nset xlabel 'x [mm]'\nset ylabel 'y [mm]'\nset cblabel "
                 "'area strain (2d x 2d cells)'\nset palette defined (-1 'blue', 0 'white', 1 "
                 "'red')\nset cbrange [-0.1:0.1]\nset title 'volumetric strain of grain-centre "
                 "triangles, 2 d cells, u_y = " +
                     title_d(r.dem[row].u_over_d) + " d'\nplot 'grain_strain_cells_" + tag +
                     ".dat' u 1:2:3 w image notitle\n",
                 800, 800);
        }
    }
    // Force chains (Fig. 1f): segments between centres of touching circles, width by force.
    {
        const auto& C = cur.sim->circles();
        std::vector<double> seg, fm;
        for (const auto& ct : cur.sim->contacts()) {
            if (ct.bonded)
                continue;
            const dem::Vec2 b = C.position[size_t(ct.circle_j)];
            const dem::Vec2 a = ct.circle_i >= 0 ? C.position[size_t(ct.circle_i)] : ct.point;
            seg.insert(seg.end(), {a.x(), a.y(), b.x(), b.y()});
            fm.push_back(ct.force_on_j.norm());
        }
        const size_t nc = fm.size();
        h5::write(g, "chain_xy", seg, {2 * nc, 2}, "m");
        h5::write(g, "chain_force", fm, {nc}, "N");
        xdmf::SegmentSet ss;
        ss.time = r.dem[row].time_s;
        ss.n = nc;
        ss.xy_ref = f + "/chain_xy";
        ss.attributes.push_back({"force_magnitude", f + "/chain_force", {nc}});
        chains_x.add(ss);
        const double fmax = nc ? *std::max_element(fm.begin(), fm.end()) : 1;
        std::ostringstream o;
        o << "# x_mm y_mm dx_mm dy_mm force_N (circle centre to centre)\n";
        for (size_t k = 0; k < nc; ++k)
            o << fmt(seg[4 * k] * mm) << ' ' << fmt(seg[4 * k + 1] * mm) << ' '
              << fmt((seg[4 * k + 2] - seg[4 * k]) * mm) << ' '
              << fmt((seg[4 * k + 3] - seg[4 * k + 1]) * mm) << ' ' << fmt(fm[k]) << '\n';
        rd.write_text("fig1f_chains_" + tag + ".dat", o.str());
        std::ostringstream m;
        for (const auto& p : cur.membrane)
            m << fmt(p.x * mm) << ' ' << fmt(p.y * mm) << '\n';
        if (!cur.membrane.empty())
            m << fmt(cur.membrane[0].x * mm) << ' ' << fmt(cur.membrane[0].y * mm) << '\n';
        rd.write_text("membrane_" + tag + ".dat", m.str());
        const auto& row_ = r.dem[row];
        std::ostringstream circ;
        circ << "set object 1 circle at " << fmt(row_.black.cx * mm) << ","
             << fmt(row_.black.cy * mm) << " size "
             << fmt(0.5 * r.settings.circle_diameter_d * d * mm)
             << " fs empty border lc rgb 'black' lw 2 front\nset object 2 circle at "
             << fmt(row_.blue.cx * mm) << "," << fmt(row_.blue.cy * mm) << " size "
             << fmt(0.5 * r.settings.circle_diameter_d * d * mm)
             << " fs empty border lc rgb 'blue' lw 2 front\nset object 3 rect from "
             << fmt(r.plate_x_left_m * mm) << "," << fmt((row_.plate_y_front_m - d) * mm) << " to "
             << fmt(r.plate_x_right_m * mm) << "," << fmt(row_.plate_y_front_m * mm)
             << " fc rgb 'gray30' fs solid front\n";
        plot(rd, "fig1f_chains_" + tag,
             "set size ratio -1\nset xlabel 'x [mm]'\nset ylabel 'y [mm]'\nset cblabel 'contact "
             "force [N]'\nset palette defined (0 '#d9d9d9', 1 'orange', 2 'black')\nset cbrange "
             "[0:" +
                 fmt(fmax) +
                 "]\nset title 'force chains, membrane, plate "
                 "and measurement circles (Fig. 13d) at u_y = " +
                 title_d(row_.u_over_d) + " d'\n" + circ.str() + "plot 'fig1f_chains_" + tag +
                 ".dat' u 1:2:3:4:5 w vectors nohead lw 2 lc palette notitle, 'membrane_" + tag +
                 ".dat' w lp pt 7 ps 0.4 lc rgb 'red' t 'membrane'\n",
             800, 800);
    }
}

void liquid_maps(const PaperResult& r, RunDirectory& rd, h5::Handle& h5f, size_t k,
                 const std::string& tag, xdmf::Collection& coll) {
    const LiquidField f = read_liquid_field(r.inputs.fields[k].path, r.inputs.lattice_origin_x,
                                            r.inputs.lattice_origin_y);
    const auto poly = membrane_at(r.dem, r.membranes, f.time_s);
    const auto mask = polygon_mask(f, poly);
    std::vector<double> dp(f.nx * f.ny, nan_v), inside(f.nx * f.ny, 0);
    for (size_t q = 0; q < dp.size(); ++q) {
        if (exchange::carries_liquid(f.node_kind[q]))
            dp[q] = f.pressure_change[q];
        inside[q] = mask[q];
    }
    const bool have_speed = r.plate_speed_m_s > 0;
    const auto speed = have_speed ? speed_over_plate_speed(f, r.plate_speed_m_s) : dp;
    h5::Handle g = h5::open_or_create_group(h5f, "liquid/" + tag);
    h5::attr(g, "u_over_d", r.liquid[k].u_over_d);
    h5::attr(g, "time", f.time_s);
    h5::write(g, "pressure_change", dp, {f.ny, f.nx}, "Pa");
    h5::write(g, "speed_over_plate_speed", speed, {f.ny, f.nx}, "1");
    h5::write(g, "inside_assembly", inside, {f.ny, f.nx}, "1");
    xdmf::UniformGrid2D grid;
    grid.time = f.time_s;
    grid.nx = f.nx;
    grid.ny = f.ny;
    grid.origin_x = f.node_x(0);
    grid.origin_y = f.node_y(0);
    grid.dx = grid.dy = f.dx;
    const std::string ref = "paper_fields.h5:/liquid/" + tag;
    for (const char* nm : {"pressure_change", "speed_over_plate_speed", "inside_assembly"})
        grid.attributes.push_back({nm, ref + "/" + nm, {f.ny, f.nx}});
    coll.add(grid);
    const double mm = 1e3;
    std::ostringstream o;
    o << "# x_mm y_mm dp_Pa speed_over_plate_speed inside (NaN: no liquid), rows by y\n";
    for (size_t j = 0; j < f.ny; ++j) {
        for (size_t i = 0; i < f.nx; ++i) {
            const size_t q = j * f.nx + i;
            o << fmt(f.node_x(i) * mm) << ' ' << fmt(f.node_y(j) * mm) << ' '
              << (std::isfinite(dp[q]) ? fmt(dp[q]) : "NaN") << ' '
              << (std::isfinite(speed[q]) ? fmt(speed[q]) : "NaN") << ' ' << int(mask[q]) << '\n';
        }
        o << '\n';
    }
    std::ostringstream m;
    for (const auto& p : poly)
        m << fmt(p.x * mm) << ' ' << fmt(p.y * mm) << '\n';
    if (!poly.empty())
        m << fmt(poly[0].x * mm) << ' ' << fmt(poly[0].y * mm) << '\n';
    rd.write_text("liquid_membrane_" + tag + ".dat", m.str());
    rd.write_text("liquid_" + tag + ".dat", o.str());
    double amax = 0;
    for (size_t q = 0; q < dp.size(); ++q)
        if (mask[q] && std::isfinite(dp[q]))
            amax = std::max(amax, std::abs(dp[q]));
    if (amax == 0)
        amax = 1;
    plot(rd, "fig11_dp_" + tag,
         "set size ratio -1\nset xlabel 'x [mm]'\nset ylabel 'y [mm]'\nset cblabel 'liquid "
         "pressure change [Pa]'\nset palette defined (-1 'blue', 0 'white', 1 'red')\nset "
         "cbrange [" +
             fmt(-amax) + ":" + fmt(amax) +
             "]\nset title 'liquid pressure change at u_y = " + title_d(r.liquid[k].u_over_d) +
             " d'\nplot 'liquid_" + tag + ".dat' u 1:2:3 w image notitle, 'liquid_membrane_" + tag +
             ".dat' w l lc rgb 'black' t 'membrane'\n",
         800, 800);
    if (have_speed)
        plot(rd, "fig12_speed_" + tag,
             "set size ratio -1\nset xlabel 'x [mm]'\nset ylabel 'y [mm]'\nset cblabel '|u_l| / "
             "v_{plate}'\nset palette rgb 33,13,10\nset cbrange [0:*]\nset title 'liquid speed / "
             "plate speed at u_y = " +
                 title_d(r.liquid[k].u_over_d) + " d'\nplot 'liquid_" + tag +
                 ".dat' u 1:2:4 w image notitle, 'liquid_membrane_" + tag +
                 ".dat' w l lc rgb 'black' t 'membrane'\n",
             800, 800);
}

} // namespace

nlohmann::json headline_figures(const PaperResult& r) {
    nlohmann::json j;
    const auto& F = r.inputs.dem_figures;
    auto fig = [&](const char* key) { return F.contains(key) ? F[key] : nlohmann::json(); };
    j["grains"] = r.grains;
    j["e0"] = fig("void_ratio");
    j["f_pk0"] = fig("packing_fraction_measurement_circles");
    j["F0"] = fig("F0_N");
    j["F0_unit"] = "N";
    j["mean_diameter_m"] = r.d_mean_m;
    j["plate_speed_m_s"] = r.plate_speed_m_s;
    j["plate_width_m"] = r.plate_x_right_m - r.plate_x_left_m;
    j["dem_states"] = r.dem.size();
    j["lbm_fields"] = r.liquid.size();
    j["liquid"] = !r.liquid.empty();
    const auto& last = r.dem.back();
    j["final_u_over_d"] = last.u_over_d;
    j["area_initial_m2"] = r.area_initial_m2;
    j["eps_vol_final"] = last.eps_vol;
    double emin = 0, emax = 0;
    for (const auto& x : r.dem) {
        emin = std::min(emin, x.eps_vol);
        emax = std::max(emax, x.eps_vol);
    }
    j["eps_vol_min"] = emin;
    j["eps_vol_max"] = emax;
    j["mean_dp_final_Pa"] = r.liquid.empty() ? nlohmann::json() : num(r.liquid.back().mean_dp_Pa);
    j["liquid_nodes_final"] =
        r.liquid.empty() ? nlohmann::json() : nlohmann::json(r.liquid.back().nodes);
    // Peak plate stress: the dense timeseries where there is one, else the snapshots.
    double peak = -1e300, at = 0;
    const auto& ts = r.inputs.timeseries;
    std::string src = "snapshots";
    if (ts.has("plate_displacement_m") && ts.has("plate_stress_N_per_m")) {
        const auto& u = ts.at("plate_displacement_m");
        const auto& s = ts.at("plate_stress_N_per_m");
        for (size_t k = 0; k < u.size(); ++k)
            if (s[k] > peak) {
                peak = s[k];
                at = u[k] / r.d_mean_m;
            }
        src = "dem/timeseries.csv";
    } else
        for (const auto& x : r.dem)
            if (x.plate_stress_N_m > peak) {
                peak = x.plate_stress_N_m;
                at = x.u_over_d;
            }
    // The same past the first d: the peak of Fig. 13a's curve without the contact transient
    // that a plate starting against a pre-stressed pack shows in its first fraction of d.
    double peak1 = -1e300, at1 = 0;
    if (src == "dem/timeseries.csv") {
        const auto& u = ts.at("plate_displacement_m");
        const auto& s = ts.at("plate_stress_N_per_m");
        for (size_t k = 0; k < u.size(); ++k)
            if (u[k] >= r.d_mean_m && s[k] > peak1) {
                peak1 = s[k];
                at1 = u[k] / r.d_mean_m;
            }
    } else
        for (const auto& x : r.dem)
            if (x.u_over_d >= 1 && x.plate_stress_N_m > peak1) {
                peak1 = x.plate_stress_N_m;
                at1 = x.u_over_d;
            }
    j["peak_plate_stress_beyond_1d"] = peak1 > -1e300 ? nlohmann::json(peak1) : nlohmann::json();
    j["peak_plate_stress_beyond_1d_at_d"] = peak1 > -1e300 ? nlohmann::json(at1) : nlohmann::json();
    // Does the curve peak and soften (C, D) or rise without a peak (A, B)? The raw maxima above
    // are single samples; this judges 0.5 d running means (plate_softening.hpp).
    j["plate_stress_softens"] = nlohmann::json();
    if (src == "dem/timeseries.csv") {
        const auto& u = ts.at("plate_displacement_m");
        std::vector<double> u_over_d(u.size());
        for (size_t k = 0; k < u.size(); ++k)
            u_over_d[k] = u[k] / r.d_mean_m;
        if (const auto ps = plate_softening(u_over_d, ts.at("plate_stress_N_per_m"))) {
            j["plate_stress_running_peak"] = ps->peak_N_m;
            j["plate_stress_running_peak_at_d"] = ps->peak_at_d;
            j["plate_stress_last_d_mean"] = ps->last_d_mean_N_m;
            j["plate_stress_last_d_over_peak"] = ps->last_d_mean_N_m / ps->peak_N_m;
            j["plate_stress_softens"] = ps->softens;
            j["plate_stress_peak_in_startup"] = ps->peak_in_startup;
            const auto& noise = ps->window_noise_N_m;
            j["plate_stress_window_noise"] = noise ? nlohmann::json(*noise) : nlohmann::json();
            j["plate_stress_drop_over_noise"] =
                noise && *noise > 0 ? nlohmann::json((ps->peak_N_m - ps->last_d_mean_N_m) / *noise)
                                    : nlohmann::json();
        }
    }
    j["peak_plate_stress"] = peak;
    j["peak_plate_stress_unit"] = "N/m";
    j["peak_plate_stress_at_d"] = at;
    j["peak_plate_stress_source"] = src;
    // What holds the sample against the plate, over the late half of the travel (fractions of
    // the plate's push; force_balance.hpp).
    if (const auto& fb = r.force_balance) {
        j["plate_force_late_N"] = fb->late_plate_N;
        j["plate_force_share_membrane"] = fb->share_membrane;
        j["plate_force_share_liquid"] = fb->share_liquid;
        j["plate_force_share_walls"] = fb->share_walls;
        j["force_imbalance_late"] = fb->imbalance;
    }
    j["final_plate_stress_N_per_m"] = last.plate_stress_N_m;
    auto peak_q = [&](bool black, const char* prefix) {
        double q = -1e300, u = 0;
        for (const auto& x : r.dem) {
            const auto& c = black ? x.black : x.blue;
            if (c.q(r.settings.q_deviator) > q) {
                q = c.q(r.settings.q_deviator);
                u = x.u_over_d;
            }
        }
        j[std::string("peak_q_") + prefix] = q;
        j[std::string("peak_q_") + prefix + "_at_d"] = u;
        const auto& c = black ? last.black : last.blue;
        j[std::string("final_p_") + prefix] = c.p;
        j[std::string("final_q_") + prefix] = c.q(r.settings.q_deviator);
        j[std::string("final_e_") + prefix] = c.void_ratio;
        j[std::string("initial_p_") + prefix] = (black ? r.dem[0].black : r.dem[0].blue).p;
        j[std::string("initial_e_") + prefix] = (black ? r.dem[0].black : r.dem[0].blue).void_ratio;
        j[std::string("bodies_in_") + prefix] = c.bodies;
        // Where the circle sticks out of the sample its figures are of the part inside.
        double least = 1;
        for (const auto& x : r.dem)
            least = std::min(least, (black ? x.black : x.blue).inside_fraction);
        j[std::string("inside_fraction_min_") + prefix] = least;
    };
    peak_q(true, "black");
    peak_q(false, "blue");
    j["q_unit"] = "N/m";
    j["q_convention"] = q_convention(r.settings.q_deviator);
    j["M_fit"] = r.M() ? num(r.M()->slope) : nlohmann::json();
    j["M_fit_sd"] = r.M() ? num(r.M()->slope_sd) : nlohmann::json();
    j["M_fit_r2"] = r.M() ? num(r.M()->r2) : nlohmann::json();
    j["M_fit_ratio_cv"] = r.M() ? num(r.M()->ratio_cv) : nlohmann::json();
    j["M_fit_black"] = r.M_black ? num(r.M_black->slope) : nlohmann::json();
    j["M_fit_black_ratio_cv"] = r.M_black ? num(r.M_black->ratio_cv) : nlohmann::json();
    j["M_fit_blue"] = r.M_blue ? num(r.M_blue->slope) : nlohmann::json();
    j["M_fit_blue_ratio_cv"] = r.M_blue ? num(r.M_blue->ratio_cv) : nlohmann::json();
    j["M_fit_points"] = r.M() ? r.M()->points : 0;
    j["M_fit_q_full"] = r.M_full ? num(r.M_full->slope) : nlohmann::json();
    j["M_fit_q_half"] = r.M_half ? num(r.M_half->slope) : nlohmann::json();
    j["M_paper"] = 0.428;
    j["M_fit_window"] =
        "u_y >= " + fmt(r.settings.steady_from_fraction) + " x final u_y, black and blue circles";
    j["csl_gamma"] = r.csl ? num(r.csl->gamma) : nlohmann::json();
    j["csl_lambda"] = r.csl ? num(r.csl->lambda) : nlohmann::json();
    // Both circles' late states pooled: two clusters that hardly move give a line through two
    // points, the offset between the circles rather than a slope of either (the paper's line
    // is across simulations: mush-analyze paper-compare). Its R^2 and count say how much of a
    // line it is.
    j["csl_r2"] = r.csl ? num(r.csl->r2) : nlohmann::json();
    j["csl_points"] = r.csl ? nlohmann::json(r.csl->points) : nlohmann::json();
    j["circle_diameter_m"] = r.settings.circle_diameter_d * r.d_mean_m;
    j["circle_gap_m"] = r.settings.gap_d * r.d_mean_m;
    j["circles_follow_plate"] = r.settings.circles_follow_plate;
    j["notes"] = r.notes;
    return j;
}

nlohmann::json write_paper_report(const PaperResult& r, RunDirectory& rd,
                                  const nlohmann::json& config, double wall_total_start) {
    const double t0 = wall_seconds();
    write_series(r, rd);
    series_plots(r, rd);
    // Maps at the chosen displacements and at the end.
    const double u_end = r.dem.back().u_over_d;
    std::vector<double> targets;
    for (double t : r.settings.map_at_d)
        if (t <= u_end + 1e-9)
            targets.push_back(t);
    targets.push_back(u_end);
    AtomicFile af(rd.file("paper_fields.h5"));
    {
        h5::Handle f = h5::create_file(af.temp_path());
        h5::Handle s = h5::open_or_create_group(f, "series");
        std::vector<double> u, st, ev, pb, qb, eb, pu, qu, eu;
        for (const auto& x : r.dem) {
            u.push_back(x.u_over_d);
            st.push_back(x.plate_stress_N_m);
            ev.push_back(x.eps_vol);
            pb.push_back(x.black.p);
            qb.push_back(x.black.q(r.settings.q_deviator));
            eb.push_back(x.black.void_ratio);
            pu.push_back(x.blue.p);
            qu.push_back(x.blue.q(r.settings.q_deviator));
            eu.push_back(x.blue.void_ratio);
        }
        const hsize_t n = u.size();
        h5::write(s, "u_over_d", u, {n}, "1");
        h5::write(s, "plate_stress", st, {n}, "N/m");
        h5::write(s, "eps_vol", ev, {n}, "1");
        h5::write(s, "black_p", pb, {n}, "N/m");
        h5::write(s, "black_q", qb, {n}, "N/m");
        h5::write(s, "black_e", eb, {n}, "1");
        h5::write(s, "blue_p", pu, {n}, "N/m");
        h5::write(s, "blue_q", qu, {n}, "N/m");
        h5::write(s, "blue_e", eu, {n}, "1");
        if (!r.liquid.empty()) {
            std::vector<double> lu, dp;
            for (const auto& x : r.liquid) {
                lu.push_back(x.u_over_d);
                dp.push_back(x.mean_dp_Pa);
            }
            h5::write(s, "liquid_u_over_d", lu, {lu.size()}, "1");
            h5::write(s, "mean_dp", dp, {dp.size()}, "Pa");
        }
        xdmf::Collection gx("grains"), tx("strain_triangles"), cx("force_chains"),
            lx("liquid_maps");
        const DemState ref = load_dem_state(r.dem[0].file);
        // One map per label: two states can round to the same u_y / d (the last snapshot and
        // the final state of a run), and a label names one group in paper_fields.h5.
        std::vector<std::string> done_dem, done_lbm;
        for (double t : targets) {
            const size_t k = nearest(r.dem, t);
            const std::string tag = label_of(r.dem[k].u_over_d);
            if (std::find(done_dem.begin(), done_dem.end(), tag) == done_dem.end()) {
                done_dem.push_back(tag);
                grain_maps(r, rd, f, k, ref, tag, gx, tx, cx);
            }
            if (!r.liquid.empty()) {
                const size_t q = nearest(r.liquid, t);
                const std::string ltag = label_of(r.liquid[q].u_over_d);
                if (std::find(done_lbm.begin(), done_lbm.end(), ltag) == done_lbm.end()) {
                    done_lbm.push_back(ltag);
                    liquid_maps(r, rd, f, q, ltag, lx);
                }
            }
        }
        gx.write(rd.file("grain_maps.xmf"));
        tx.write(rd.file("strain_triangles.xmf"));
        cx.write(rd.file("force_chains.xmf"));
        if (!r.liquid.empty())
            lx.write(rd.file("liquid_maps.xmf"));
    }
    af.commit();
    Summary sum;
    sum.program("mush-analyze paper");
    sum.config(config);
    const auto fig = headline_figures(r);
    for (auto it = fig.begin(); it != fig.end(); ++it)
        sum.set(it.key(), it.value());
    sum.wall_time("dem_states", r.wall_s_dem);
    sum.wall_time("liquid_fields", r.wall_s_liquid);
    sum.wall_time("report", wall_seconds() - t0);
    sum.wall_time("total", wall_seconds() - wall_total_start);
    sum.write(rd);
    return fig;
}

} // namespace mush::analysis::paper
