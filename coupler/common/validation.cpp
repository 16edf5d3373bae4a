#include "validation.hpp"

#include "run_directory.hpp"

#include <cmath>
#include <cstdio>
#include <sstream>

namespace mush::validation {

Metric Metric::within(std::string name, double value, double reference, double tolerance,
                      std::string unit) {
    return Metric{std::move(name), value, reference, tolerance, std::move(unit), Test::Within};
}
Metric Metric::at_most(std::string name, double value, double limit, std::string unit) {
    return Metric{std::move(name), value, limit, 0.0, std::move(unit), Test::AtMost};
}
Metric Metric::at_least(std::string name, double value, double floor, std::string unit) {
    return Metric{std::move(name), value, floor, 0.0, std::move(unit), Test::AtLeast};
}

bool Metric::pass() const {
    if (!std::isfinite(value))
        return false;
    switch (test) {
    case Test::Within: return std::fabs(value - reference) <= tolerance;
    case Test::AtMost: return value <= reference;
    case Test::AtLeast: return value >= reference;
    }
    return false;
}

std::string Metric::test_symbol() const {
    switch (test) {
    case Test::Within: return "+/-";
    case Test::AtMost: return "<=";
    case Test::AtLeast: return ">=";
    }
    return "?";
}

void Registry::add(Case c) {
    cases_.push_back(std::move(c));
}

std::vector<CaseOutcome> run(const Registry& r, const std::vector<std::string>& prefixes,
                             bool exact, bool print_progress) {
    std::vector<CaseOutcome> out;
    for (const auto& c : r.cases()) {
        bool selected = prefixes.empty();
        for (const auto& p : prefixes)
            selected = selected || (exact ? c.name == p : c.name.rfind(p, 0) == 0);
        if (!selected)
            continue;
        if (print_progress)
            std::fprintf(stderr, "running %s ...\n", c.name.c_str());
        CaseOutcome o;
        o.name = c.name;
        double t0 = wall_seconds();
        try {
            CaseResult res = c.run();
            o.metrics = std::move(res.metrics);
            o.notes = std::move(res.notes);
            o.pass = !o.metrics.empty();
            for (const auto& m : o.metrics)
                o.pass = o.pass && m.pass();
        } catch (const std::exception& e) {
            o.error = e.what();
            o.pass = false;
        }
        o.wall_s = wall_seconds() - t0;
        out.push_back(std::move(o));
    }
    return out;
}

std::string table(const std::vector<CaseOutcome>& outcomes) {
    std::ostringstream os;
    char line[512];
    std::snprintf(line, sizeof line, "%-32s %-28s %14s %4s %14s %11s %-8s %s\n", "case", "metric",
                  "value", "", "reference", "tolerance", "unit", "pass");
    os << line;
    for (const auto& o : outcomes) {
        if (!o.error.empty()) {
            std::snprintf(line, sizeof line, "%-32s ERROR: %s\n", o.name.c_str(), o.error.c_str());
            os << line;
            continue;
        }
        for (const auto& m : o.metrics) {
            std::snprintf(line, sizeof line, "%-32s %-28s %14.6g %4s %14.6g %11.3g %-8s %s\n",
                          o.name.c_str(), m.name.c_str(), m.value, m.test_symbol().c_str(),
                          m.reference, m.tolerance, m.unit.c_str(), m.pass() ? "yes" : "NO");
            os << line;
        }
        for (const auto& n : o.notes)
            os << "    " << o.name << ": " << n << "\n";
    }
    size_t passed = 0;
    for (const auto& o : outcomes)
        passed += o.pass ? 1 : 0;
    os << passed << " passed, " << (outcomes.size() - passed) << " failed\n";
    return os.str();
}

nlohmann::json to_json(const std::vector<CaseOutcome>& outcomes) {
    nlohmann::json cases = nlohmann::json::array();
    for (const auto& o : outcomes) {
        nlohmann::json metrics = nlohmann::json::array();
        for (const auto& m : o.metrics)
            metrics.push_back({{"name", m.name},
                               {"value", m.value},
                               {"reference", m.reference},
                               {"tolerance", m.tolerance},
                               {"unit", m.unit}});
        cases.push_back(
            {{"name", o.name}, {"pass", o.pass}, {"wall_s", o.wall_s}, {"metrics", metrics}});
    }
    return {{"cases", cases}};
}

int command(const Registry& r, const std::vector<std::string>& args, const std::string& program) {
    std::vector<std::string> names;
    bool exact = false;
    for (const auto& a : args) {
        if (a == "--exact")
            exact = true;
        else
            names.push_back(a);
    }
    const auto outcomes = run(r, names, exact, true);
    std::fputs(table(outcomes).c_str(), stdout);
    if (outcomes.empty()) {
        std::string asked;
        for (const auto& n : names)
            asked += " " + n;
        std::fprintf(stderr, "%s validate: no case matches%s\n", program.c_str(),
                     asked.empty() ? " (none registered)" : (":" + asked).c_str());
        return 2;
    }
    for (const auto& o : outcomes)
        if (!o.pass)
            return 1;
    return 0;
}

} // namespace mush::validation
