#pragma once
// XDMF 2 (the dialect ParaView's "Xdmf Reader" opens) beside HDF5 data: temporal collections of
// 2D uniform grids (lattice fields) and of point sets (grains, circles) with attributes that point
// into HDF5 datasets. The HDF5 paths are relative to the .xmf file, so a run directory can move.
#include <filesystem>
#include <string>
#include <vector>

namespace mush::xdmf {

struct Attribute {
    std::string name;
    std::string h5_ref;       // "file.h5:/group/dataset"
    std::vector<size_t> dims; // dataset shape as stored
    bool vector = false;      // last dimension is a 2- or 3-component vector
    std::string number_type = "Float";
    int precision = 8;
};

struct UniformGrid2D {
    double time = 0;
    size_t nx = 0, ny = 0;                             // nodes
    double origin_x = 0, origin_y = 0, dx = 1, dy = 1; // m
    std::vector<Attribute> attributes; // node-centred, shape [ny, nx] or [ny, nx, 2]
};

struct PointSet {
    double time = 0;
    size_t n = 0;
    std::string xy_ref; // "file.h5:/group/position", shape [n, 2], m
    std::vector<Attribute> attributes;
};

// A line-segment set (force chains, walls): `xy_ref` [2n, 2] points, consecutive pairs.
struct SegmentSet {
    double time = 0;
    size_t n = 0;
    std::string xy_ref;
    std::vector<Attribute> attributes; // cell-centred, [n] or [n, 2]
};

class Collection {
  public:
    explicit Collection(std::string name) : name_(std::move(name)) {}
    void add(const UniformGrid2D& g);
    void add(const PointSet& p);
    void add(const SegmentSet& s);
    std::string xml() const;                             // a complete .xmf document
    void write(const std::filesystem::path& path) const; // atomic

  private:
    std::string name_;
    std::vector<std::string> grids_;
};

} // namespace mush::xdmf
