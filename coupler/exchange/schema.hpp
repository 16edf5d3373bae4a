#pragma once
// The exchange schema: every dataset that crosses between processes, with its shape, type and SI
// unit. This header is the whole contract: an executable that writes and reads these messages
// through exchange channels can play the DEM or LBM role. Bump `schema_version` on any change.
//
// Shapes are written with symbolic dimensions. A symbol ("n_bodies", "ny", ...) takes its value
// from the first dataset that uses it and must agree everywhere else in the same message.
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace mush::exchange {

// 2: step and time are root datasets (shape {1}), not attributes, so that an image of the same
// layout can be rewritten in place (docs/exchange.md).
inline constexpr int64_t schema_version = 2;

enum class DType : uint8_t { F64, I64, U8 };
const char* dtype_name(DType t);

// What the values of a dataset must be, beyond finite (value_check.hpp checks it on receipt).
struct ValueRange {
    enum class Kind : uint8_t {
        Any,          // any finite value
        Positive,     // > 0 (a radius, a mass)
        UnitInterval, // in [0, 1] (a fraction)
        IndexOf,      // an integer in [0, n) where n is the symbolic dimension `of`
        Code,         // an integer in [0, count) (an enumeration)
    };
    Kind kind = Kind::Any;
    std::string of;     // IndexOf: the dimension indexed ("n_bodies")
    int64_t count = 0;  // Code: how many codes there are
    double max_abs = 0; // if > 0: |value| <= max_abs as well (a length in a sample, in m)
};

// Lengths of a DEM sample (positions, offsets, radii, wall ends) are within 1 km: beyond that a
// value is a unit error or a blown-up state, and turning it into lattice indices overflows.
inline constexpr double max_sample_length_m = 1e3;

struct DatasetSpec {
    std::string name; // HDF5 path inside the message image, e.g. "bodies/position"
    DType dtype;
    std::vector<std::string> dims; // symbolic ("n_bodies") or literal ("2")
    std::string unit;              // SI; "1" for dimensionless, "-" for identifiers and codes
    std::string description;
    ValueRange range = {};
};

// "> 0", "[0, 1]", "index into n_bodies", "code 0-4", "magnitude <= 1000" ("" for none): for
// messages and the docs.
std::string range_text(const ValueRange& r);

struct MessageSpec {
    std::string name;      // "dem_state", ...
    std::string direction; // "dem -> coupler", for documentation and error messages
    std::vector<DatasetSpec> datasets;
    const DatasetSpec* find(std::string_view dataset) const;
};

// DEM -> coupler: the grain state after the DEM's substeps.
const MessageSpec& dem_state();
// coupler -> LBM: per-node solid fraction, solid velocity and node kind.
const MessageSpec& lbm_input();
// LBM -> coupler: per-node hydrodynamic force on the solid and liquid pressure change.
const MessageSpec& lbm_output();
// coupler -> DEM: per-body force and torque from the liquid.
const MessageSpec& dem_input();

const std::vector<const MessageSpec*>& all_messages();
const MessageSpec* find_message(std::string_view name);

// Markdown table of every message and dataset (docs/exchange-schema.md is generated from it).
std::string schema_markdown();

} // namespace mush::exchange
