#include "grain_liquid/job_pool.hpp"

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <exception>
#include <mutex>
#include <omp.h>
#include <thread>
#include <vector>

namespace mush::diagnose::grain_liquid {

// A member is one core's work for its whole run: an ensemble of 3 on 2 slots would leave a core
// idle for a member's run. Measured (600-grain members of member_600.ini, 2 cores, alone):
// 1 member 38.5 s, 2 at once 37.6 s, 3 at once 62.0 s against 76 s as 2 then 1.
void run_pooled(size_t n, int workers, const std::function<void(size_t)>& fn) {
    std::atomic<size_t> next{0};
    std::mutex m;
    std::condition_variable taken;
    std::exception_ptr error;
    auto run = [&](size_t i) {
        {
            std::lock_guard<std::mutex> g(m); // orders the take before the wake-up below
        }
        taken.notify_all(); // the tail (below) waits for all but the last job to be taken
        try {
            fn(i);
        } catch (...) {
            std::lock_guard<std::mutex> g(m);
            if (!error)
                error = std::current_exception();
        }
    };
    auto work = [&] {
        omp_set_num_threads(1);
        for (size_t i; (i = next++) < n;)
            run(i);
    };
    const size_t slots = size_t(std::max(1, std::min<int>(workers, int(n))));
    std::vector<std::thread> t;
    for (size_t w = 0; w < slots; ++w)
        t.emplace_back(work);
    if (slots > 1 && n % slots == 1)
        t.emplace_back([&] {
            omp_set_num_threads(1);
            {
                std::unique_lock<std::mutex> g(m);
                taken.wait(g, [&] { return next.load() >= n - 1; });
            }
            for (size_t i; (i = next++) < n;)
                run(i);
        });
    for (auto& x : t)
        x.join();
    if (error)
        std::rethrow_exception(error);
}

} // namespace mush::diagnose::grain_liquid
