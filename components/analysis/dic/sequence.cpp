#include "dic/sequence.hpp"

#include "common/error.hpp"
#include "common/h5io.hpp"
#include "common/progress.hpp"
#include "common/run_directory.hpp"
#include "common/xdmf.hpp"
#include "dic/correlate.hpp"
#include "dic/strain.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace mush::analysis {

double sample_grid(const DicField& f, const std::vector<double>& val, double x, double y) {
    const double gx = (x - f.x0) / f.step, gy = (y - f.y0) / f.step_y;
    if (!(gx >= 0 && gy >= 0 && gx <= f.nx - 1 && gy <= f.ny - 1))
        return std::numeric_limits<double>::quiet_NaN();
    const int i = std::min(static_cast<int>(gx), std::max(0, f.nx - 2));
    const int j = std::min(static_cast<int>(gy), std::max(0, f.ny - 2));
    const double tx = gx - i, ty = gy - j;
    auto at = [&](int ii, int jj) {
        ii = std::min(ii, f.nx - 1);
        jj = std::min(jj, f.ny - 1);
        return val[f.index(ii, jj)];
    };
    return (1 - ty) * ((1 - tx) * at(i, j) + tx * at(i + 1, j)) +
           ty * ((1 - tx) * at(i, j + 1) + tx * at(i + 1, j + 1));
}

std::vector<DicField> accumulate_sequence(const ImageStack& st, const DicSettings& s0,
                                          std::vector<double>* valid_fraction) {
    if (st.size() < 2)
        throw InputError("DIC of a stack needs at least 2 frames; the stack has " +
                         std::to_string(st.size()));
    std::vector<DicField> out;
    DicSettings s = s0;
    DicField acc;
    Progress prog("dic", static_cast<double>(st.size() - 1), "frame pairs");
    for (size_t k = 1; k < st.size(); ++k) {
        DicStats stats;
        DicField inc = correlate(st.frames[k - 1], st.frames[k], s, &stats);
        if (valid_fraction)
            valid_fraction->push_back(double(stats.valid) / std::max<size_t>(1, stats.points));
        if (k == 1) {
            acc = inc;
        } else {
            for (int j = 0; j < acc.ny; ++j)
                for (int i = 0; i < acc.nx; ++i) {
                    const size_t q = acc.index(i, j);
                    if (!acc.valid(q))
                        continue;
                    const double x = acc.x(i) + acc.u[q], y = acc.y(j) + acc.v[q];
                    const double du = sample_grid(inc, inc.u, x, y);
                    const double dv = sample_grid(inc, inc.v, x, y);
                    acc.u[q] += du;
                    acc.v[q] += dv;
                    acc.quality[q] = std::min(acc.quality[q], sample_grid(inc, inc.quality, x, y));
                    if (!std::isfinite(acc.quality[q]))
                        acc.quality[q] = 0;
                }
        }
        compute_strains(acc, s.strain_window);
        out.push_back(acc);
        // Next pair: seed around the median increment of this one (frames move steadily).
        std::vector<double> us, vs;
        for (size_t q = 0; q < inc.size(); ++q)
            if (inc.valid(q)) {
                us.push_back(inc.u[q]);
                vs.push_back(inc.v[q]);
            }
        if (!us.empty()) {
            std::nth_element(us.begin(), us.begin() + us.size() / 2, us.end());
            std::nth_element(vs.begin(), vs.begin() + vs.size() / 2, vs.end());
            s.guess_u = us[us.size() / 2];
            s.guess_v = vs[vs.size() / 2];
        }
        prog.update(static_cast<double>(k));
    }
    prog.finish();
    return out;
}

SequenceReport correlate_sequence(const ImageStack& st, const DicSettings& s,
                                  const std::filesystem::path& outdir,
                                  const nlohmann::json& config) {
    const double t0 = wall_seconds();
    RunDirectory rd(outdir);
    rd.log().line("DIC of a " + std::to_string(st.size()) + "-frame stack, subset " +
                  std::to_string(s.subset) + " px, step " + std::to_string(s.step) + " px");
    std::vector<double> vf;
    auto fields = accumulate_sequence(st, s, &vf);
    SequenceReport rep;
    rep.pairs = fields.size();
    rep.points = fields.empty() ? 0 : fields[0].size();
    for (double v : vf)
        rep.mean_valid_fraction += v / vf.size();

    const double px = st.pixel_size_m > 0 ? st.pixel_size_m : 1.0;
    AtomicFile af(rd.file("dic.h5"));
    xdmf::Collection coll("dic");
    {
        h5::Handle f = h5::create_file(af.temp_path());
        h5::attr(f, "pixel_size", st.pixel_size_m);
        for (size_t k = 0; k < fields.size(); ++k) {
            const DicField& d = fields[k];
            char name[32], csv[32];
            std::snprintf(name, sizeof name, "frame_%04zu", k + 1);
            std::snprintf(csv, sizeof csv, "dic_%04zu.csv", k + 1);
            write_dic_csv(rd.file(csv), d);
            h5::Handle g = h5::open_or_create_group(f, name);
            const std::vector<hsize_t> dims{hsize_t(d.ny), hsize_t(d.nx)};
            h5::write(g, "u", d.u, dims, "px");
            h5::write(g, "v", d.v, dims, "px");
            h5::write(g, "exx", d.exx, dims, "1");
            h5::write(g, "eyy", d.eyy, dims, "1");
            h5::write(g, "exy", d.exy, dims, "1");
            h5::write(g, "quality", d.quality, dims, "1");
            const double time = k + 1 < st.info.size() && std::isfinite(st.info[k + 1].time_s)
                                    ? st.info[k + 1].time_s
                                    : double(k + 1);
            h5::attr(g, "time", time);
            xdmf::UniformGrid2D grid;
            grid.time = time;
            grid.nx = d.nx;
            grid.ny = d.ny;
            grid.origin_x = d.x0 * px;
            grid.origin_y = d.y0 * px;
            grid.dx = d.step * px;
            grid.dy = d.step_y * px;
            for (const char* a : {"u", "v", "exx", "eyy", "exy", "quality"})
                grid.attributes.push_back({a, std::string("dic.h5:/") + name + "/" + a,
                                           {size_t(d.ny), size_t(d.nx)}});
            coll.add(grid);
        }
    }
    af.commit();
    coll.write(rd.file("dic.xmf"));
    rep.wall_s = wall_seconds() - t0;
    Summary sum;
    sum.program("mush-analyze dic");
    sum.config(config);
    sum.set("frame_pairs", rep.pairs);
    sum.set("points_per_frame", rep.points);
    sum.set("mean_valid_fraction", rep.mean_valid_fraction);
    sum.wall_time("dic", rep.wall_s);
    sum.write(rd);
    rd.log().line("wrote " + std::to_string(rep.pairs) + " accumulated fields");
    return rep;
}

} // namespace mush::analysis
