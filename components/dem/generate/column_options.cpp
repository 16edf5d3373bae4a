#include "generate/column_options.hpp"

#include "common/options.hpp"

namespace mush::dem {

void declare_column_options(mush::Options& o) {
    o.text("column.stage", "load",
           "generate | load (dry load step: E_oed) | consolidate "
           "(load step in the liquid) | hold (grains fixed)",
           {"generate", "load", "consolidate", "hold"});
    o.integer("column.disks", 200, "1", "number of disks", 1, 10000000);
    o.real("column.width", 1.44e-3, "m", "inner width of the box", 0, 10, true);
    o.real("column.min_diameter", 108e-6, "m", "smallest disk diameter", 0, 1, true);
    o.real("column.max_diameter", 132e-6, "m", "largest disk diameter", 0, 1, true);
    o.real("column.density", 2500, "kg/m^3", "disk density", 0, 1e6, true);
    o.real("column.initial_packing", 0.5, "1", "packing of the random placement", 0.05, 0.7);
    o.real("column.kn", 0.5, "N/m", "linear normal stiffness, disk-disk", 0, 1e12, true);
    o.real("column.kn_wall", 0.5, "N/m", "linear normal stiffness, disk-wall", 0, 1e12, true);
    o.real("column.kappa", 2, "1", "normal-to-shear stiffness ratio", 0, 1e6, true);
    o.real("column.friction", 0.3, "1", "disk-disk friction (walls are frictionless)", 0, 10);
    o.real("column.preload", 0.0144, "N/m", "lid stress of the generated column (2D)", 0, 1e12,
           true);
    o.real("column.load", 0.0036, "N/m", "lid stress step of the load stages (2D)", 0, 1e12, true);
    o.real("column.servo_max_speed", 0.05, "m/s", "lid speed limit", 0, 1e6, true);
    o.real("column.settle_damping", 0.7, "1", "PFC local damping of the dry stages", 0, 1);
    o.real("column.settle_speed", 1e-5, "m/s", "dry stages settle below this speed", 0, 1e6, true);
    o.integer("column.max_steps", 200000, "1", "step limit of each dry settle", 1);
    o.real("column.load_ramp_time", 0, "s",
           "consolidate: the lid stress rises linearly over this time (0: a step)", 0, 1e6);
    o.integer("column.steps", 1000, "1", "consolidate without a coupler: steps to run", 0);
    o.integer("column.seed", 1, "1", "random seed of the placement", 0);
}

} // namespace mush::dem
