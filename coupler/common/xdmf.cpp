#include "xdmf.hpp"

#include "run_directory.hpp"

#include <sstream>

namespace mush::xdmf {

namespace {
std::string dims_string(const std::vector<size_t>& dims) {
    std::string s;
    for (size_t d : dims)
        s += (s.empty() ? "" : " ") + std::to_string(d);
    return s;
}

std::string data_item(const std::string& ref, const std::vector<size_t>& dims,
                      const std::string& type, int precision) {
    std::ostringstream os;
    os << "<DataItem Dimensions=\"" << dims_string(dims) << "\" NumberType=\"" << type
       << "\" Precision=\"" << precision << "\" Format=\"HDF\">" << ref << "</DataItem>";
    return os.str();
}

std::string attribute(const Attribute& a, const char* center) {
    std::ostringstream os;
    os << "      <Attribute Name=\"" << a.name << "\" AttributeType=\""
       << (a.vector ? "Vector" : "Scalar") << "\" Center=\"" << center << "\">\n        "
       << data_item(a.h5_ref, a.dims, a.number_type, a.precision) << "\n      </Attribute>\n";
    return os.str();
}
} // namespace

void Collection::add(const UniformGrid2D& g) {
    std::ostringstream os;
    os.precision(17);
    // XDMF orders 2DCoRectMesh dimensions and origin/spacing slowest first: (y, x).
    os << "    <Grid Name=\"lattice\" GridType=\"Uniform\">\n"
       << "      <Time Value=\"" << g.time << "\"/>\n"
       << "      <Topology TopologyType=\"2DCoRectMesh\" Dimensions=\"" << g.ny << " " << g.nx
       << "\"/>\n"
       << "      <Geometry GeometryType=\"ORIGIN_DXDY\">\n"
       << "        <DataItem Dimensions=\"2\" NumberType=\"Float\" Precision=\"8\" "
          "Format=\"XML\">"
       << g.origin_y << " " << g.origin_x << "</DataItem>\n"
       << "        <DataItem Dimensions=\"2\" NumberType=\"Float\" Precision=\"8\" "
          "Format=\"XML\">"
       << g.dy << " " << g.dx << "</DataItem>\n"
       << "      </Geometry>\n";
    for (const auto& a : g.attributes)
        os << attribute(a, "Node");
    os << "    </Grid>\n";
    grids_.push_back(os.str());
}

void Collection::add(const PointSet& p) {
    std::ostringstream os;
    os.precision(17);
    os << "    <Grid Name=\"points\" GridType=\"Uniform\">\n"
       << "      <Time Value=\"" << p.time << "\"/>\n"
       << "      <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" << p.n << "\"/>\n"
       << "      <Geometry GeometryType=\"XY\">\n        "
       << data_item(p.xy_ref, {p.n, 2}, "Float", 8) << "\n      </Geometry>\n";
    for (const auto& a : p.attributes)
        os << attribute(a, "Node");
    os << "    </Grid>\n";
    grids_.push_back(os.str());
}

void Collection::add(const SegmentSet& s) {
    std::ostringstream os;
    os.precision(17);
    os << "    <Grid Name=\"segments\" GridType=\"Uniform\">\n"
       << "      <Time Value=\"" << s.time << "\"/>\n"
       << "      <Topology TopologyType=\"Polyline\" NodesPerElement=\"2\" NumberOfElements=\""
       << s.n << "\"/>\n"
       << "      <Geometry GeometryType=\"XY\">\n        "
       << data_item(s.xy_ref, {2 * s.n, 2}, "Float", 8) << "\n      </Geometry>\n";
    for (const auto& a : s.attributes)
        os << attribute(a, "Cell");
    os << "    </Grid>\n";
    grids_.push_back(os.str());
}

std::string Collection::xml() const {
    std::ostringstream os;
    os << "<?xml version=\"1.0\" ?>\n<!DOCTYPE Xdmf SYSTEM \"Xdmf.dtd\" []>\n"
       << "<Xdmf Version=\"2.0\">\n <Domain>\n"
       << "  <Grid Name=\"" << name_ << "\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
    for (const auto& g : grids_)
        os << g;
    os << "  </Grid>\n </Domain>\n</Xdmf>\n";
    return os.str();
}

void Collection::write(const std::filesystem::path& path) const {
    write_file_atomic(path, xml());
}

} // namespace mush::xdmf
