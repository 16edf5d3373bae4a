#include "schema.hpp"

#include "node_kind.hpp"

#include <sstream>

namespace mush::exchange {

const char* dtype_name(DType t) {
    switch (t) {
    case DType::F64: return "float64";
    case DType::I64: return "int64";
    case DType::U8: return "uint8";
    }
    return "?";
}

std::string range_text(const ValueRange& r) {
    std::string t;
    switch (r.kind) {
    case ValueRange::Kind::Any: break;
    case ValueRange::Kind::Positive: t = "> 0"; break;
    case ValueRange::Kind::UnitInterval: t = "[0, 1]"; break;
    case ValueRange::Kind::IndexOf: t = "index into " + r.of; break;
    case ValueRange::Kind::Code: t = "code 0-" + std::to_string(r.count - 1); break;
    }
    if (r.max_abs > 0) {
        std::ostringstream b;
        b << "magnitude <= " << r.max_abs;
        t += (t.empty() ? "" : ", ") + b.str();
    }
    return t;
}

namespace {
const ValueRange positive{ValueRange::Kind::Positive, "", 0, 0};
const ValueRange length{ValueRange::Kind::Any, "", 0, max_sample_length_m};
const ValueRange positive_length{ValueRange::Kind::Positive, "", 0, max_sample_length_m};
const ValueRange body_index{ValueRange::Kind::IndexOf, "n_bodies", 0, 0};
} // namespace

const DatasetSpec* MessageSpec::find(std::string_view dataset) const {
    for (const auto& d : datasets)
        if (d.name == dataset)
            return &d;
    return nullptr;
}

const MessageSpec& dem_state() {
    static const MessageSpec spec{
        "dem_state",
        "dem -> coupler",
        {
            {"bodies/id", DType::I64, {"n_bodies"}, "-", "body identifier (stable over the run)"},
            {"bodies/position", DType::F64, {"n_bodies", "2"}, "m", "centroid position", length},
            {"bodies/angle", DType::F64, {"n_bodies"}, "rad", "orientation"},
            {"bodies/velocity", DType::F64, {"n_bodies", "2"}, "m/s", "centroid velocity"},
            {"bodies/angular_velocity", DType::F64, {"n_bodies"}, "rad/s", "angular velocity"},
            {"bodies/mass",
             DType::F64,
             {"n_bodies"},
             "kg",
             "mass (for the DEM thickness)",
             positive},
            {"bodies/inertia",
             DType::F64,
             {"n_bodies"},
             "kg m^2",
             "moment of inertia about centroid",
             positive},
            {"circles/body",
             DType::I64,
             {"n_circles"},
             "-",
             "index into bodies of the owner",
             body_index},
            {"circles/offset",
             DType::F64,
             {"n_circles", "2"},
             "m",
             "centre in the body frame",
             length},
            {"circles/radius", DType::F64, {"n_circles"}, "m", "radius", positive_length},
            {"walls/endpoints", DType::F64, {"n_walls", "4"}, "m", "segment x0 y0 x1 y1", length},
            {"walls/velocity", DType::F64, {"n_walls", "2"}, "m/s", "translation velocity"},
            {"membrane/body",
             DType::I64,
             {"n_membrane"},
             "-",
             "membrane bodies in chain order (closed polygon)",
             body_index},
        }};
    return spec;
}

const MessageSpec& lbm_input() {
    static const MessageSpec spec{
        "lbm_input",
        "coupler -> lbm",
        {
            {"solid_fraction",
             DType::F64,
             {"ny", "nx"},
             "1",
             "solid area fraction per node",
             {ValueRange::Kind::UnitInterval, "", 0, 0}},
            {"solid_velocity",
             DType::F64,
             {"ny", "nx", "2"},
             "m/s",
             "rigid-body velocity of the solid (or moving wall) at the node"},
            {"node_kind",
             DType::U8,
             {"ny", "nx"},
             "-",
             "mush::exchange::NodeKind code",
             {ValueRange::Kind::Code, "", node_kind_count, 0}},
        }};
    return spec;
}

const MessageSpec& lbm_output() {
    static const MessageSpec spec{
        "lbm_output",
        "lbm -> coupler",
        {
            {"hydro_force",
             DType::F64,
             {"ny", "nx", "2"},
             "N",
             "force of the liquid on the solid in the node (for the LBM thickness)"},
            {"pressure",
             DType::F64,
             {"ny", "nx"},
             "Pa",
             "liquid pressure change (rho - rho0) c_s^2"},
        }};
    return spec;
}

const MessageSpec& dem_input() {
    static const MessageSpec spec{
        "dem_input",
        "coupler -> dem",
        {
            {"body_force", DType::F64, {"n_bodies", "2"}, "N", "hydrodynamic force on each body"},
            {"body_torque", DType::F64, {"n_bodies"}, "N m", "hydrodynamic torque about centroid"},
        }};
    return spec;
}

const std::vector<const MessageSpec*>& all_messages() {
    static const std::vector<const MessageSpec*> all{&dem_state(), &lbm_input(), &lbm_output(),
                                                     &dem_input()};
    return all;
}

const MessageSpec* find_message(std::string_view name) {
    for (const auto* m : all_messages())
        if (m->name == name)
            return m;
    return nullptr;
}

std::string schema_markdown() {
    std::ostringstream os;
    os << "Schema version " << schema_version << ". Every message is one complete HDF5 file image "
       << "with root attributes `schema_version` (int64), `message` (string) and `command` "
       << "(string: advance, checkpoint or stop), root datasets `step` (int64, shape {1}, unit 1) "
       << "and `time` (float64, shape {1}, s), and the datasets below; every dataset has a "
       << "`units` attribute. Datasets are contiguous and uncompressed, so that a writer can "
       << "rewrite an image of the same layout in place and a reader can recognise one.\n\n";
    for (const auto* m : all_messages()) {
        os << "### `" << m->name << "` (" << m->direction << ")\n\n"
           << "| dataset | dtype | shape | unit | values | meaning |\n|---|---|---|---|---|---|\n";
        for (const auto& d : m->datasets) {
            std::string shape;
            for (const auto& s : d.dims)
                shape += (shape.empty() ? "" : ", ") + s;
            os << "| `" << d.name << "` | " << dtype_name(d.dtype) << " | [" << shape << "] | "
               << d.unit << " | " << range_text(d.range) << " | " << d.description << " |\n";
        }
        os << "\n";
    }
    return os.str();
}

} // namespace mush::exchange
