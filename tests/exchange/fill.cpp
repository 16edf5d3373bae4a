#include "fill.hpp"

#include <random>

using namespace mush::exchange;

Message filled_message(const MessageSpec& spec, const std::map<std::string, size_t>& dims,
                       uint64_t seed) {
    std::mt19937_64 rng(seed);
    Message m(spec);
    m.step = static_cast<int64_t>(seed);
    m.time_s = 1e-3 * static_cast<double>(seed);
    for (const auto& d : spec.datasets) {
        std::vector<size_t> shape;
        size_t n = 1;
        for (const auto& s : d.dims) {
            size_t v = (s[0] >= '0' && s[0] <= '9') ? std::stoul(s) : dims.at(s);
            shape.push_back(v);
            n *= v;
        }
        // Values inside the schema's range (value_check.hpp refuses the others on receipt).
        const auto range = d.range.kind;
        switch (d.dtype) {
        case DType::F64: {
            const bool positive = range == ValueRange::Kind::Positive;
            const bool fraction = range == ValueRange::Kind::UnitInterval;
            std::uniform_real_distribution<double> u(positive ? 0.5 : fraction ? 0.0 : -1.0, 1.0);
            std::vector<double> v(n);
            for (auto& x : v)
                x = u(rng);
            m.put(d.name, std::move(v), shape);
            break;
        }
        case DType::I64: {
            std::vector<int64_t> v(n);
            const uint64_t limit =
                range == ValueRange::Kind::IndexOf ? dims.at(d.range.of) : uint64_t{100000};
            for (size_t i = 0; i < n; ++i)
                v[i] = static_cast<int64_t>(rng() % limit);
            m.put(d.name, std::move(v), shape);
            break;
        }
        case DType::U8: {
            std::vector<uint8_t> v(n);
            for (auto& x : v)
                x = static_cast<uint8_t>(rng() % 5);
            m.put(d.name, std::move(v), shape);
            break;
        }
        }
    }
    return m;
}
