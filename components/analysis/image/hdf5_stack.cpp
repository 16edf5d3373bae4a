#include "image/hdf5_stack.hpp"

#include "common/error.hpp"
#include "common/h5io.hpp"
#include "common/run_directory.hpp"
#include "common/xdmf.hpp"
#include "tiff/tiff_io.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>

namespace mush::analysis {
namespace {

std::string frame_name(size_t k) {
    char b[32];
    std::snprintf(b, sizeof b, "frame_%06zu", k);
    return b;
}

std::string lower_ext(const std::filesystem::path& p) {
    std::string e = p.extension().string();
    std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return std::tolower(c); });
    return e;
}

// Reads a dataset of any integer or float class as float (HDF5 converts).
std::vector<float> read_as_float(hid_t loc, const std::string& name, std::vector<hsize_t>& shape,
                                 int rank) {
    h5::quiet();
    if (!h5::exists(loc, name))
        throw InputError("HDF5 file '" + h5::file_name(loc) + "' has no dataset '" + name + "'");
    h5::Handle ds(H5Dopen2(loc, name.c_str(), H5P_DEFAULT));
    h5::Handle ftype(H5Dget_type(ds));
    const H5T_class_t cls = H5Tget_class(ftype);
    if (cls != H5T_INTEGER && cls != H5T_FLOAT)
        throw InputError("dataset '" + name + "' in '" + h5::file_name(loc) +
                         "' is not numeric; expected grey values");
    h5::Handle space(H5Dget_space(ds));
    if (H5Sget_simple_extent_ndims(space) != rank)
        throw InputError("dataset '" + name + "' in '" + h5::file_name(loc) + "' has rank " +
                         std::to_string(H5Sget_simple_extent_ndims(space)) + ", expected " +
                         std::to_string(rank) + (rank == 3 ? " [frames, ny, nx]" : " [ny, nx]"));
    shape.assign(static_cast<size_t>(rank), 0);
    H5Sget_simple_extent_dims(space, shape.data(), nullptr);
    hsize_t n = 1;
    for (auto s : shape)
        n *= s;
    std::vector<float> out(n);
    if (n && H5Dread(ds, H5T_NATIVE_FLOAT, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()) < 0)
        throw InputError("cannot read dataset '" + name + "' in '" + h5::file_name(loc) + "'");
    return out;
}

} // namespace

void write_h5_stack(const std::filesystem::path& path, const ImageStack& st, int bits) {
    if (bits != 16 && bits != 32)
        throw InputError("HDF5 stacks are written as 16-bit counts or 32-bit float, not " +
                         std::to_string(bits) + " bits");
    if (st.frames.empty())
        throw InputError("refusing to write an empty image stack to '" + path.string() + "'");
    AtomicFile af(path);
    xdmf::Collection coll("images");
    {
        h5::Handle f = h5::create_file(af.temp_path());
        h5::Handle g = h5::open_or_create_group(f, "images");
        h5::attr(g, "pixel_size", st.pixel_size_m);
        h5::attr(g, "frame_count", static_cast<int64_t>(st.size()));
        h5::attr(g, "bits_per_sample", static_cast<int64_t>(bits));
        h5::attr(g, "metadata_json", st.metadata.dump());
        std::vector<double> times(st.size());
        const hsize_t ny = st.height(), nx = st.width();
        for (size_t k = 0; k < st.size(); ++k) {
            const Image& im = st.frames[k];
            if (!im.same_shape(st.frames[0]))
                throw InputError("inconsistent stack for '" + path.string() + "': frame " +
                                 std::to_string(k) + " differs in size from frame 0");
            const std::string name = frame_name(k);
            if (bits == 16) {
                std::vector<uint16_t> v(im.size());
                for (size_t i = 0; i < v.size(); ++i) {
                    const float x = std::isfinite(im.pixels[i]) ? im.pixels[i] : 0.f;
                    v[i] = static_cast<uint16_t>(std::clamp(std::round(x), 0.f, 65535.f));
                }
                h5::write(g, name, v, {ny, nx}, "counts");
            } else {
                h5::write(g, name, im.pixels, {ny, nx}, "1");
            }
            const FrameInfo fi = k < st.info.size() ? st.info[k] : FrameInfo{};
            times[k] = std::isfinite(fi.time_s) ? fi.time_s : double(k);
            h5::Handle ds(H5Dopen2(g, name.c_str(), H5P_DEFAULT));
            h5::attr(ds, "time", times[k]);
            h5::attr(ds, "label", fi.label.empty() ? name : fi.label);

            xdmf::UniformGrid2D grid;
            grid.time = times[k];
            grid.nx = nx;
            grid.ny = ny;
            const double px = st.pixel_size_m > 0 ? st.pixel_size_m : 1.0;
            grid.dx = grid.dy = px;
            xdmf::Attribute a;
            a.name = "intensity";
            a.h5_ref = path.filename().string() + ":/images/" + name;
            a.dims = {size_t(ny), size_t(nx)};
            a.number_type = bits == 16 ? "UInt" : "Float";
            a.precision = bits == 16 ? 2 : 4;
            grid.attributes.push_back(a);
            coll.add(grid);
        }
        h5::write(g, "time", times, {hsize_t(times.size())}, "s");
        // Beamline-like metadata: numeric keys as attributes of /instrument (names carry units).
        h5::Handle inst = h5::open_or_create_group(f, "instrument");
        for (auto it = st.metadata.begin(); it != st.metadata.end(); ++it) {
            if (it.value().is_number())
                h5::attr(inst, it.key(), it.value().get<double>());
            else if (it.value().is_string())
                h5::attr(inst, it.key(), it.value().get<std::string>());
        }
    }
    af.commit();
    std::filesystem::path xmf = path;
    xmf.replace_extension(".xmf");
    coll.write(xmf);
}

ImageStack read_h5_stack(const std::string& spec) {
    std::string file = spec, dataset;
    const auto colon = spec.find(":/");
    if (colon != std::string::npos) {
        file = spec.substr(0, colon);
        dataset = spec.substr(colon + 1);
    }
    h5::Handle f = h5::open_file(file);
    ImageStack st;
    if (!dataset.empty()) {
        std::vector<hsize_t> shape;
        auto v = read_as_float(f, dataset, shape, 3);
        const size_t n = shape[0], ny = shape[1], nx = shape[2];
        if (n == 0 || ny == 0 || nx == 0)
            throw InputError("dataset '" + dataset + "' in '" + file + "' holds no frames");
        for (size_t k = 0; k < n; ++k) {
            Image im(static_cast<int>(nx), static_cast<int>(ny));
            std::copy(v.begin() + k * nx * ny, v.begin() + (k + 1) * nx * ny, im.pixels.begin());
            st.push(std::move(im));
        }
        return st;
    }
    if (!h5::exists(f, "images"))
        throw InputError("HDF5 file '" + file +
                         "' has no /images group; name a 3D dataset as FILE.h5:/path");
    h5::Handle g = h5::open_group(f, "images");
    if (h5::has_attr(g, "pixel_size"))
        st.pixel_size_m = h5::read_attr_double(g, "pixel_size");
    if (h5::has_attr(g, "bits_per_sample"))
        st.bits_per_sample = static_cast<int>(h5::read_attr_int(g, "bits_per_sample"));
    if (h5::has_attr(g, "metadata_json")) {
        auto j = nlohmann::json::parse(h5::read_attr_string(g, "metadata_json"), nullptr, false);
        if (!j.is_discarded())
            st.metadata = j;
    }
    const int64_t n = h5::has_attr(g, "frame_count") ? h5::read_attr_int(g, "frame_count") : 0;
    for (int64_t k = 0; k < n || (n == 0 && h5::exists(g, frame_name(size_t(k)))); ++k) {
        const std::string name = frame_name(static_cast<size_t>(k));
        if (!h5::exists(g, name))
            throw InputError("inconsistent stack '" + file + "': frame_count says " +
                             std::to_string(n) + " frames but /images/" + name + " is missing");
        std::vector<hsize_t> shape;
        auto v = read_as_float(g, name, shape, 2);
        Image im(static_cast<int>(shape[1]), static_cast<int>(shape[0]));
        if (!st.frames.empty() && !im.same_shape(st.frames[0]))
            throw InputError("inconsistent stack '" + file + "': /images/" + name + " is " +
                             std::to_string(shape[1]) + "x" + std::to_string(shape[0]) +
                             " px, frame 0 is " + std::to_string(st.width()) + "x" +
                             std::to_string(st.height()) + " px");
        im.pixels = std::move(v);
        FrameInfo fi;
        h5::Handle ds(H5Dopen2(g, name.c_str(), H5P_DEFAULT));
        if (h5::has_attr(ds, "time"))
            fi.time_s = h5::read_attr_double(ds, "time");
        if (h5::has_attr(ds, "label"))
            fi.label = h5::read_attr_string(ds, "label");
        st.push(std::move(im), std::move(fi));
    }
    if (st.frames.empty())
        throw InputError("HDF5 stack '" + file + "' holds no frames under /images");
    return st;
}

ImageStack read_stack(const std::string& spec) {
    const std::string file = spec.substr(0, spec.find(":/"));
    const std::string e = lower_ext(file);
    if (e == ".tif" || e == ".tiff")
        return read_tiff(file);
    if (e == ".h5" || e == ".hdf5" || e == ".hdf" || e == ".nxs")
        return read_h5_stack(spec);
    throw InputError("image file '" + file + "': unknown extension '" + e +
                     "'; expected .tif/.tiff or .h5/.hdf5");
}

Image read_image(const std::string& spec) {
    ImageStack st = read_stack(spec);
    return std::move(st.frames.front());
}

} // namespace mush::analysis
