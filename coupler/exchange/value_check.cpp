#include "value_check.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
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

// Whether every value is finite and in its range: a branch-free pass the compiler vectorises
// (a message is checked on every receive; the loop below, which names the bad element, runs only
// when this one fails). NaN fails every comparison, so it fails each test here.
bool all_f64_ok(const DatasetSpec& d, const std::vector<double>& v) {
    double lo = -std::numeric_limits<double>::max(), hi = std::numeric_limits<double>::max();
    bool strict_lo = false;
    if (d.range.kind == ValueRange::Kind::Positive) {
        lo = 0;
        strict_lo = true;
    } else if (d.range.kind == ValueRange::Kind::UnitInterval) {
        lo = 0;
        hi = 1;
    }
    if (d.range.max_abs > 0) {
        lo = std::max(lo, -d.range.max_abs);
        hi = std::min(hi, d.range.max_abs);
    }
    const double* x = v.data();
    const size_t n = v.size();
    size_t out_of_range = 0; // a count, not a flag: this form of the loop GCC vectorises
    if (strict_lo)
        for (size_t i = 0; i < n; ++i)
            out_of_range += !(x[i] > lo) | !(x[i] <= hi);
    else
        for (size_t i = 0; i < n; ++i)
            out_of_range += !(x[i] >= lo) | !(x[i] <= hi);
    return out_of_range == 0;
}

void check_f64(const std::string& name, const DatasetSpec& d, const std::vector<double>& v) {
    if (all_f64_ok(d, v))
        return;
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
    size_t out_of_range = 0; // branch-free first, as all_f64_ok
    for (size_t i = 0; i < v.size(); ++i)
        out_of_range += (static_cast<int64_t>(v[i]) < 0) | (static_cast<int64_t>(v[i]) >= n);
    if (out_of_range == 0)
        return;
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
