// The validation registry's selection and the exit status of a component's `validate` command
// (common/validation.hpp): what the CI's validation.* entries and a user's
// `mush-lbm validate NAME` rely on.
#include "common/validation.hpp"

#include <catch2/catch.hpp>
#include <stdexcept>

using mush::validation::CaseResult;
using mush::validation::Metric;
using mush::validation::Registry;

namespace {
Registry three_cases_and_a_throw() {
    Registry r;
    r.add({"demo.pass", "a case within its tolerance", [] {
               return CaseResult{{Metric::within("x", 1.0005, 1.0, 1e-3)}, {}};
           }});
    r.add({"demo.fail", "a case beyond its tolerance", [] {
               return CaseResult{{Metric::at_most("error", 0.2, 0.1)}, {}};
           }});
    r.add({"demo.passing_too", "its name starts with demo.pass", [] {
               return CaseResult{{Metric::at_least("y", 3.0, 2.0)}, {}};
           }});
    r.add({"other.throws", "a case that throws",
           []() -> CaseResult { throw std::runtime_error("no lattice"); }});
    return r;
}
} // namespace

TEST_CASE("run selects cases by prefix, or by exact name, and records a throw as a failure") {
    const Registry r = three_cases_and_a_throw();
    CHECK(mush::validation::run(r, {}, false, false).size() == 4);
    CHECK(mush::validation::run(r, {"demo."}, false, false).size() == 3);
    CHECK(mush::validation::run(r, {"demo.pass"}, false, false).size() == 2); // and passing_too
    const auto exact = mush::validation::run(r, {"demo.pass"}, true, false);
    REQUIRE(exact.size() == 1);
    CHECK(exact[0].pass);
    const auto thrown = mush::validation::run(r, {"other"}, false, false);
    REQUIRE(thrown.size() == 1);
    CHECK_FALSE(thrown[0].pass);
    CHECK(thrown[0].error == "no lattice");
}

TEST_CASE("the validate command exits 0 when all selected pass, 1 when one fails, 2 on no match") {
    const Registry r = three_cases_and_a_throw();
    CHECK(mush::validation::command(r, {"demo.pass", "--exact"}, "test") == 0);
    CHECK(mush::validation::command(r, {"demo.pass"}, "test") == 0); // both by prefix pass
    CHECK(mush::validation::command(r, {"demo.fail", "--exact"}, "test") == 1);
    CHECK(mush::validation::command(r, {"demo."}, "test") == 1);
    CHECK(mush::validation::command(r, {"other"}, "test") == 1);
    CHECK(mush::validation::command(r, {"demo.pas", "--exact"}, "test") == 2);
    CHECK(mush::validation::command(r, {"nothing"}, "test") == 2);
    CHECK(mush::validation::command(Registry{}, {}, "test") == 2);
}
