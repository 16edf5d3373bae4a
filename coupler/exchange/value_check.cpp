#include "value_check.hpp"

#include <cmath>
#include <cstdio>
#include <string>

namespace mush::exchange {

namespace {

std::string number(double x) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.6g", x);
    return buf;
}

std::string bad(const std::string& message, const DatasetSpec& d, size_t i,
                const std::string& value, const std::string& expected) {
    return message + ": dataset '" + d.name + "' element " + std::to_string(i) + " is " + value +
           "; expected " + expected;
}

void check_f64(const std::string& name, const DatasetSpec& d, const std::vector<double>& v) {
    const auto kind = d.range.kind;
    for (size_t i = 0; i < v.size(); ++i) {
        const double x = v[i];
        if (!std::isfinite(x))
            throw SchemaError(name + ": dataset '" + d.name + "' element " + std::to_string(i) +
                              " is " + std::to_string(x) +
                              " (not finite: the sender's state has blown up)");
        if ((kind == ValueRange::Kind::Positive && !(x > 0)) ||
            (kind == ValueRange::Kind::UnitInterval && !(x >= 0 && x <= 1)) ||
            (d.range.max_abs > 0 && !(std::abs(x) <= d.range.max_abs)))
            throw SchemaError(bad(name, d, i, number(x) + (d.unit == "1" ? "" : " " + d.unit),
                                  range_text(d.range) + (d.unit == "1" ? "" : " " + d.unit)));
    }
}

// Integers that index a dimension or name a code: in [0, n).
template <typename T>
void check_index(const Message& m, const DatasetSpec& d, const std::vector<T>& v) {
    int64_t n = 0;
    std::string what;
    if (d.range.kind == ValueRange::Kind::IndexOf) {
        n = static_cast<int64_t>(m.dim(d.range.of));
        what = "an index into " + d.range.of + " = " + std::to_string(n) + ", in [0, " +
               std::to_string(n - 1) + "]";
    } else if (d.range.kind == ValueRange::Kind::Code) {
        n = d.range.count;
        what = "a code in [0, " + std::to_string(n - 1) + "]";
    } else {
        return;
    }
    for (size_t i = 0; i < v.size(); ++i)
        if (static_cast<int64_t>(v[i]) < 0 || static_cast<int64_t>(v[i]) >= n)
            throw SchemaError(
                bad(m.spec().name, d, i, std::to_string(static_cast<int64_t>(v[i])), what));
}

} // namespace

void check_values(const Message& m) {
    const std::string& name = m.spec().name;
    if (m.command != "advance" && m.command != "checkpoint" && m.command != "stop")
        throw SchemaError(name + ": command '" + m.command +
                          "' is not one of advance, checkpoint, stop");
    for (const auto& d : m.spec().datasets) {
        if (!m.has(d.name))
            continue;
        switch (d.dtype) {
        case DType::F64: check_f64(name, d, m.f64(d.name)); break;
        case DType::I64: check_index(m, d, m.i64(d.name)); break;
        case DType::U8: check_index(m, d, m.u8(d.name)); break;
        }
    }
    if (!std::isfinite(m.time_s))
        throw SchemaError(name + ": time " + std::to_string(m.time_s) + " s is not finite");
}

} // namespace mush::exchange
