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
        switch (d.dtype) {
        case DType::F64: {
            std::uniform_real_distribution<double> u(-1.0, 1.0);
            std::vector<double> v(n);
            for (auto& x : v)
                x = u(rng);
            m.put(d.name, std::move(v), shape);
            break;
        }
        case DType::I64: {
            std::vector<int64_t> v(n);
            for (size_t i = 0; i < n; ++i)
                v[i] = static_cast<int64_t>(rng() % 100000);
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
