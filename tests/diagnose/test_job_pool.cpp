// The pool that runs ensemble members (grain_liquid/job_pool.hpp): every job once, at most
// `workers` at a time, except that a last job left alone in its round joins the round before.
#include "grain_liquid/job_pool.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <mutex>
#include <stdexcept>
#include <thread>
#include <vector>

using mush::diagnose::grain_liquid::run_pooled;

namespace {
// Runs n jobs of `ms` milliseconds each; returns the most that ran at once.
int peak_concurrency(size_t n, int workers, int ms, std::vector<int>* calls = nullptr) {
    std::atomic<int> running{0}, peak{0};
    std::mutex m;
    run_pooled(n, workers, [&](size_t i) {
        const int now = ++running;
        int p = peak.load();
        while (now > p && !peak.compare_exchange_weak(p, now)) {
        }
        if (calls) {
            std::lock_guard<std::mutex> g(m);
            ++(*calls)[i];
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(ms));
        --running;
    });
    return peak.load();
}
} // namespace

TEST_CASE("every job runs exactly once, whatever the batch and the slots", "[job_pool]") {
    for (size_t n = 0; n <= 7; ++n)
        for (int workers = 1; workers <= 3; ++workers) {
            std::vector<int> calls(n, 0);
            peak_concurrency(n, workers, 1, &calls);
            INFO("n " << n << ", workers " << workers);
            CHECK(std::all_of(calls.begin(), calls.end(), [](int c) { return c == 1; }));
        }
}

TEST_CASE("an ensemble of 3 on 2 slots runs at once; one of 4 two at a time", "[job_pool]") {
    // 3 = 1 x 2 + 1: the third would run alone after the first two; it starts beside them.
    CHECK(peak_concurrency(3, 2, 300) == 3);
    // 5 = 2 x 2 + 1: the fifth joins the second round.
    CHECK(peak_concurrency(5, 2, 200) == 3);
    // Whole rounds keep to the slots.
    CHECK(peak_concurrency(4, 2, 200) == 2);
    CHECK(peak_concurrency(6, 3, 200) == 3);
    CHECK(peak_concurrency(3, 1, 50) == 1);
}

TEST_CASE("a job that throws is reported after the others have run", "[job_pool]") {
    std::atomic<int> done{0};
    CHECK_THROWS_WITH(run_pooled(5, 2,
                                 [&](size_t i) {
                                     if (i == 1)
                                         throw std::runtime_error("member 1 failed");
                                     ++done;
                                 }),
                      "member 1 failed");
    CHECK(done.load() == 4);
}
