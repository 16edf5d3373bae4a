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

Parameters column_parameters(const mush::Options& o) {
    Parameters p;
    p.thickness = o.get_real("dem.thickness");
    p.dt = 0; // dt_safety * critical unless the coupler or the user sets dem.dt
    p.dt_safety = o.get_real("dem.dt_safety");
    auto& c = p.contact;
    c.plastic = false;
    c.kn_elastic = c.kn_membrane = o.get_real("column.kn");
    c.kn_wall = o.get_real("column.kn_wall");
    c.kappa = o.get_real("column.kappa");
    c.friction = o.get_real("column.friction");
    c.wall_friction = 0;
    c.rolling = c.wall_rolling = 0;
    return p;
}

DiskColumnSpec column_spec(const mush::Options& o) {
    DiskColumnSpec s;
    s.disks = int(o.get_integer("column.disks"));
    s.width = o.get_real("column.width");
    s.min_diameter = o.get_real("column.min_diameter");
    s.max_diameter = o.get_real("column.max_diameter");
    s.density = o.get_real("column.density");
    s.initial_packing = o.get_real("column.initial_packing");
    s.parameters = column_parameters(o);
    s.preload_stress = o.get_real("column.preload");
    s.servo_max_speed = o.get_real("column.servo_max_speed");
    s.damping = o.get_real("column.settle_damping");
    s.settle_speed = o.get_real("column.settle_speed");
    s.max_steps = o.get_integer("column.max_steps");
    s.seed = uint64_t(o.get_integer("column.seed"));
    return s;
}

} // namespace mush::dem
