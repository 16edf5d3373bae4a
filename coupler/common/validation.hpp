#pragma once
// Physics validation cases (`mush validate`). A case runs a small simulation and returns metrics,
// each a measured value against a reference with a tolerance. Components register their cases
// with one call, e.g. mush::lbm::register_validation(registry).
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace mush::validation {

struct Metric {
    enum class Test { Within, AtMost, AtLeast };
    std::string name;
    double value = 0, reference = 0, tolerance = 0;
    std::string unit = "1";
    Test test = Test::Within;

    // |value - reference| <= tolerance
    static Metric within(std::string name, double value, double reference, double tolerance,
                         std::string unit = "1");
    // value <= reference (tolerance reported as 0)
    static Metric at_most(std::string name, double value, double limit, std::string unit = "1");
    // value >= reference
    static Metric at_least(std::string name, double value, double floor, std::string unit = "1");
    bool pass() const;
    std::string test_symbol() const;
};

struct CaseResult {
    std::vector<Metric> metrics;
    std::vector<std::string> notes; // printed under the table: resolution, settings used
};

struct Case {
    std::string name;        // "lbm.poiseuille"
    std::string description; // one line
    std::function<CaseResult()> run;
};

class Registry {
  public:
    void add(Case c);
    const std::vector<Case>& cases() const { return cases_; }

  private:
    std::vector<Case> cases_;
};

struct CaseOutcome {
    std::string name;
    bool pass = false;
    double wall_s = 0;
    std::vector<Metric> metrics;
    std::vector<std::string> notes;
    std::string error; // non-empty when the case threw
};

// Runs the cases whose names start with one of `prefixes` (all if empty; exact match if `exact`).
std::vector<CaseOutcome> run(const Registry& r, const std::vector<std::string>& prefixes,
                             bool exact, bool print_progress);
std::string table(const std::vector<CaseOutcome>& outcomes);
nlohmann::json to_json(const std::vector<CaseOutcome>& outcomes);

// A component's own `validate` command (`mush-dem validate [NAME...] [--exact]`, the test
// runners): runs the cases `args` selects (names as `run` takes them; "--exact" among them
// matches exactly), prints the table and returns the exit status: 0 when every selected case
// passes, 1 when one fails, 2 when no case matches (said on stderr, naming `program`).
int command(const Registry& r, const std::vector<std::string>& args, const std::string& program);

} // namespace mush::validation
