#include "app/config.hpp"

#include "common/error.hpp"
#include "generate/paper_presets.hpp"


namespace mush::dem::app {


void declare_options(mush::Options& o) {
    o.text("sample.preset", "C", "paper sample (Tables 1, 3) filling unset [sample] keys",
           {"A", "B", "C", "D", "custom"});
    o.real("sample.width", 7.5e-3, "m", "sample width (Table 1)", 0, 1, true);
    o.real("sample.height", 10e-3, "m", "sample height (Table 1)", 0, 1, true);
    o.real("sample.scale", 1, "1", "linear scale of width and height (grain count ~ scale^2)", 0,
           10, true);
    o.real("sample.density", 2620, "kg/m^3", "grain density (Table 3)", 0, 1e5, true);
    o.real("sample.mean_diameter", 130e-6, "m", "mean equivalent grain diameter (Table 1)", 0, 1,
           true);
    o.real("sample.min_diameter", 110e-6, "m", "smallest grain (Table 3)", 0, 1, true);
    o.real("sample.max_diameter", 164e-6, "m", "largest grain (Table 3)", 0, 1, true);
    o.real("sample.aspect_min", 1.0, "1", "smallest ellipse aspect ratio major/minor", 1, 10);
    o.real("sample.aspect_max", 1.6, "1", "largest ellipse aspect ratio major/minor", 1, 10);
    o.text("sample.ellipse_csv", "", "CSV of measured grains 'major,minor' in m (empty: sizes "
                                     "from the triangular distribution with the mean above)");
    o.integer("sample.measured_grains", 120, "1", "grains drawn when no CSV is given", 1, 100000);
    o.integer("sample.templates", 20, "1", "grain templates made from the measured grains", 1,
              10000);
    o.real("sample.target_packing", 0.89, "1", "packing fraction f_S,pk^0 (sets the grain count)",
           0.1, 1);
    o.integer("sample.seed", 1, "1", "random seed", 0);
    o.real("sample.size_gradient", 0, "1",
           "grain size across the sample: diameters scaled by 1 + g (x/W - 1/2), left to right "
           "(0: uniform, the paper)",
           -1.9, 1.9);
    o.real("generate.initial_packing", 0.45, "1", "packing of the random placement", 0.05, 0.6);
    o.real("generate.kn", 1e4, "N/m", "generation normal stiffness (paper: 1e4)", 0, 1e12, true);
    o.real("generate.friction", 0.3, "1", "friction during compression", 0, 10);
    o.real("generate.rolling", 0, "1", "rolling resistance during compression", 0, 10);
    o.real("generate.stress", 500, "N/m",
           "target isotropic 2D stress (paper: 500; presets A and B: 5 and 50, from their F_0)", 0,
           1e12, true);
    o.real("generate.settle_speed", 1e-7, "m/s",
           "settled when generate.settle_fraction of the grains are slower (and the walls)", 0,
           1e3, true);
    o.real("generate.settle_fraction", 0.99, "1",
           "fraction of grains that must be slower than generate.settle_speed (1: all; the rest "
           "are rattlers, grains in voids that no contact damps)",
           0.5, 1);
    o.real("generate.damping", 0.7, "1", "PFC local damping during generation", 0, 1);
    o.real("generate.dt_safety", 0.2, "1", "timestep / critical timestep in generation", 0, 1,
           true);
    o.real("generate.servo_max_speed", 0.02, "m/s", "servo wall speed limit", 0, 1e3, true);
    o.integer("generate.max_steps", 400000, "1", "generation step limit", 1);
    o.integer("generate.relax_steps", 0, "1", "steps of a second settle after the membrane is "
                                            "installed and the walls deleted (0: none)", 0);
    o.flag("generate.keep_left_wall", false,
           "keep the left wall of the compression box as a fixed wall in the shear stage (paper: "
           "sample D touched the cell wall at its left edge)");
    o.flag("generate.keep_top_wall", false,
           "keep the top wall of the compression box as a fixed wall in the shear stage: the "
           "sample is held at its top and cannot be pushed along as a whole (the paper: free "
           "surface)");
    o.text("generate.membrane_install", "stress-free",
           "membrane contacts (k_n,mem) at the end of generation: stress-free (zero force at the "
           "generated overlap) or overlap-force (k_n,mem times the overlap made at 1e4 N/m)",
           {"stress-free", "overlap-force"});
    o.integer("generate.measurement_circles", 5000, "1", "random measurement circles for f", 0);
    o.real("generate.measurement_diameter", 20, "1", "measurement circle diameter / mean d", 0,
           1000, true);
    o.real("dem.thickness", 1.0, "m",
           "out-of-plane thickness t: mass = rho * area * t (default 1 m as PFC2D treats a disk)",
           0, 10, true);
    o.real("dem.dt", 6.66e-6, "s", "timestep of the shear stage (Table 3; 0: dt_safety * "
                                   "critical)", 0, 10);
    o.real("dem.dt_safety", 0.1, "1", "timestep / critical timestep when dem.dt = 0", 0, 1, true);
    o.real("dem.damping", 0.0, "1", "PFC local damping in the shear stage (PFC default 0.7)", 0,
           1);
    o.real("dem.kn_elastic", 4e-3, "N/m", "k_n,e grain-grain (Table 3)", 0, 1e12, true);
    o.real("dem.kn_plastic", 1e-7, "N/m", "k_n,p slope after yield (Table 3)", 0, 1e12);
    o.real("dem.yield_increment", 4e-7, "m", "U_y - U_0 (Table 3)", 0, 1);
    o.real("dem.kn_membrane", 0.013, "N/m", "k_n,mem, contacts with a membrane circle", 0, 1e12,
           true);
    o.real("dem.kn_wall", 6e-3, "N/m", "k_n,g-w grain-wall (Table 3)", 0, 1e12, true);
    o.real("dem.kappa", 2.0, "1", "normal-to-shear stiffness ratio (Table 3)", 0, 1e6, true);
    o.real("dem.friction", 0.05, "1", "sliding friction mu (Table 3)", 0, 10);
    o.real("dem.rolling", 0.5, "1", "rolling resistance mu_r (Table 3)", 0, 10);
    o.real("dem.wall_friction", 0.05, "1", "friction at walls and the push plate", 0, 10);
    o.real("dem.wall_rolling", 0.5, "1", "rolling resistance at walls", 0, 10);
    o.real("dem.bond_kn", 13, "N/m^3", "membrane bond normal stiffness per area (Table 3)", 0,
           1e15);
    o.real("dem.bond_tensile", 2e10, "Pa", "bond tensile strength (Table 3)", 0, 1e30);
    o.real("dem.bond_shear", 1e10, "Pa", "bond shear strength (Table 3)", 0, 1e30);
    o.real("dem.bond_radius", 0.5, "1", "bond radius multiplier lambda (Table 3)", 0, 10);
    o.real("dem.membrane_force_fraction", 0.25, "1", "F_N / F_y of the membrane constraint", 0,
           100);
    o.real("dem.initial_contact_force", -1, "N",
           "F_0 setting U_0 = F_0/k_n,e, U_y, F_y and F_N (Table 3: A 0, B 2.52e-9, C 1.64e-8, "
           "D 3.24e-8); < 0: measured, the mean contact force of the generated pack",
           -1, 1);
    o.real("dem.gravity", 0, "m/s^2", "gravity along -y (paper: none)", -1e3, 1e3);
    o.real("dem.liquid_density", 0, "kg/m^3",
           "liquid the grains are immersed in: gravity acts on (m - rho_L V), the buoyant "
           "weight (0: dry)", 0, 1e6);
    o.real("dem.window_friction", 0, "Pa s/m",
           "grain-window friction c: the liquid film between each grain and the cell's two "
           "windows resists its motion, F = -c A v, T = -c J omega (A grain area, J its polar "
           "moment; c = 2 mu_L / film thickness; 0: off)", 0, 1e12);
    o.text("dem.membrane_reference", "absolute",
           "what counts as a membrane grain moving outward, for F_N: absolute (its velocity, "
           "the paper's Fig. 1h) or sample (its velocity relative to the membrane's mean: resists "
           "the sample's change of shape, not its translation)",
           {"absolute", "sample"});
    o.text("dem.membrane_grain_contact", "membrane",
           "the law between a membrane grain and a grain inside: membrane (linear at "
           "dem.kn_membrane, as between membrane grains) or grain (the grains' elastic-plastic "
           "law at dem.kn_elastic; the paper exempts only grain-wall and bonded membrane "
           "contacts from it)",
           {"membrane", "grain"});
}

SampleSpec sample_spec(const mush::Options& o) {
    SampleSpec s;
    s.width = o.get_real("sample.width");
    s.height = o.get_real("sample.height");
    s.mean_diameter = o.get_real("sample.mean_diameter");
    s.min_diameter = o.get_real("sample.min_diameter");
    s.max_diameter = o.get_real("sample.max_diameter");
    s.density = o.get_real("sample.density");
    s.target_packing = o.get_real("sample.target_packing");
    s.friction_generation = o.get_real("generate.friction");
    s.rolling_generation = o.get_real("generate.rolling");
    s.target_stress = o.get_real("generate.stress");
    const std::string preset = o.get_text("sample.preset");
    if (preset != "custom") {
        const PaperPreset* found = nullptr;
        for (const auto& q : paper_presets)
            if (preset.size() == 1 && q.name == preset[0])
                found = &q;
        if (!found) // the option's allowed values are the table's names; a new name needs a row
            throw InputError("sample.preset '" + preset + "' has no row in paper_presets.hpp");
        const PaperPreset& p = *found;
        auto pick = [&](const char* key, double& field, double value) {
            if (o.source(key) == "default")
                field = value;
        };
        pick("sample.width", s.width, p.width);
        pick("sample.height", s.height, p.height);
        pick("sample.mean_diameter", s.mean_diameter, p.mean_d);
        pick("sample.min_diameter", s.min_diameter, p.min_d);
        pick("sample.max_diameter", s.max_diameter, p.max_d);
        pick("sample.density", s.density, p.density);
        pick("sample.target_packing", s.target_packing, p.packing);
        pick("generate.friction", s.friction_generation, p.friction_generation);
        pick("generate.rolling", s.rolling_generation, p.rolling_generation);
        pick("generate.stress", s.target_stress, p.stress_generation);
    }
    if (!(s.min_diameter <= s.mean_diameter && s.mean_diameter <= s.max_diameter))
        throw InputError("sample: need min_diameter <= mean_diameter <= max_diameter (got " +
                         std::to_string(s.min_diameter) + ", " + std::to_string(s.mean_diameter) +
                         ", " + std::to_string(s.max_diameter) + " m)");
    s.scale = o.get_real("sample.scale");
    s.aspect_min = o.get_real("sample.aspect_min");
    s.aspect_max = o.get_real("sample.aspect_max");
    s.ellipse_csv = o.get_text("sample.ellipse_csv");
    s.measured_grains = int(o.get_integer("sample.measured_grains"));
    s.templates = int(o.get_integer("sample.templates"));
    s.seed = uint64_t(o.get_integer("sample.seed"));
    s.size_gradient = o.get_real("sample.size_gradient");
    s.initial_packing = o.get_real("generate.initial_packing");
    s.kn_generation = o.get_real("generate.kn");
    s.settle_speed = o.get_real("generate.settle_speed");
    s.settle_fraction = o.get_real("generate.settle_fraction");
    s.damping_generation = o.get_real("generate.damping");
    s.dt_safety = o.get_real("generate.dt_safety");
    s.servo_max_speed = o.get_real("generate.servo_max_speed");
    s.max_steps = o.get_integer("generate.max_steps");
    s.relax_steps = o.get_integer("generate.relax_steps");
    s.keep_left_wall = o.get_flag("generate.keep_left_wall");
    s.keep_top_wall = o.get_flag("generate.keep_top_wall");
    s.membrane_stress_free = o.get_text("generate.membrane_install") == "stress-free";
    s.measurement_circles = int(o.get_integer("generate.measurement_circles"));
    s.measurement_diameter = o.get_real("generate.measurement_diameter");
    s.shear = shear_parameters(o);
    s.yield_overlap_increment = o.get_real("dem.yield_increment");
    s.membrane_force_fraction = o.get_real("dem.membrane_force_fraction");
    s.initial_contact_force = o.get_real("dem.initial_contact_force");
    return s;
}

Parameters shear_parameters(const mush::Options& o) {
    Parameters p;
    p.thickness = o.get_real("dem.thickness");
    p.dt = o.get_real("dem.dt");
    p.dt_safety = o.get_real("dem.dt_safety");
    p.local_damping = o.get_real("dem.damping");
    p.gravity = {0, -o.get_real("dem.gravity")};
    p.liquid_density = o.get_real("dem.liquid_density");
    p.window_friction = o.get_real("dem.window_friction");
    p.membrane_relative = o.get_text("dem.membrane_reference") == "sample";
    p.membrane_grain_plastic = o.get_text("dem.membrane_grain_contact") == "grain";
    auto& c = p.contact;
    c.plastic = true;
    c.kn_elastic = o.get_real("dem.kn_elastic");
    c.kn_plastic = o.get_real("dem.kn_plastic");
    if (!(c.kn_plastic < c.kn_elastic))
        throw InputError("dem.kn_plastic must be below dem.kn_elastic");
    c.yield_overlap = o.get_real("dem.yield_increment");
    c.kn_membrane = o.get_real("dem.kn_membrane");
    c.kn_wall = o.get_real("dem.kn_wall");
    c.kappa = o.get_real("dem.kappa");
    c.friction = o.get_real("dem.friction");
    c.rolling = o.get_real("dem.rolling");
    c.wall_friction = o.get_real("dem.wall_friction");
    c.wall_rolling = o.get_real("dem.wall_rolling");
    p.bond.normal_stiffness_per_area = o.get_real("dem.bond_kn");
    p.bond.kappa = c.kappa;
    p.bond.radius_multiplier = o.get_real("dem.bond_radius");
    p.bond.tensile_strength = o.get_real("dem.bond_tensile");
    p.bond.shear_strength = o.get_real("dem.bond_shear");
    return p;
}

} // namespace mush::dem::app
