// bench/exchange: what one coupling step's exchange costs, against memcpy of the same bytes.
//
// The set: a 250 x 250 lattice field set (lbm_input + lbm_output) and a grain state of 8000
// bodies with 16,000 circles (dem_state + dem_input): every message of one coupling step.
// Measured between two real processes (fork):
//  - round trip: the parent publishes the set, the child reads every message and publishes it back,
//    the parent reads it back; reported per direction (half the ping-pong).
//  - baseline: memcpy of the same payload bytes, twice (once per direction's worth of copies is
//    what a zero-overhead shared-memory transfer would still cost), in the same run.
#include "exchange/channel.hpp"
#include "fill.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <sys/wait.h>
#include <unistd.h>
#include <vector>

using namespace mush::exchange;
using clk = std::chrono::steady_clock;

int main(int argc, char** argv) {
    int iterations = argc > 1 ? std::atoi(argv[1]) : 200;
    const std::map<std::string, size_t> dims{{"n_bodies", 8000}, {"n_circles", 16000},
                                             {"n_walls", 4},     {"n_membrane", 400},
                                             {"ny", 250},        {"nx", 250}};
    std::vector<Message> set;
    for (const auto* spec : all_messages())
        set.push_back(filled_message(*spec, dims, 11));
    size_t bytes = 0;
    for (const auto& m : set)
        bytes += m.payload_bytes();

    std::string tag = std::to_string(getpid());
    std::string down = "mush.bench." + tag + ".down", up = "mush.bench." + tag + ".up";
    Channel a = Channel::create(down, 16 << 20);
    Channel b = Channel::create(up, 16 << 20);
    pid_t child = fork();
    if (child == 0) {
        Channel in = Channel::open(down, Role::Reader);
        Channel out = Channel::open(up, Role::Writer);
        std::vector<Message> echo;
        for (const auto* spec : all_messages())
            echo.emplace_back(*spec);
        for (int it = 0; it < iterations + 5; ++it)
            for (auto& m : echo) {
                in.receive_into(m);
                out.publish(m);
            }
        _exit(0);
    }
    Channel out = Channel::open(down, Role::Writer);
    Channel in = Channel::open(up, Role::Reader);
    std::vector<double> times;
    std::vector<Message> backs;
    for (const auto* spec : all_messages())
        backs.emplace_back(*spec);
    for (int it = 0; it < iterations + 5; ++it) {
        auto t0 = clk::now();
        for (size_t k = 0; k < set.size(); ++k) {
            out.publish(set[k]);
            in.receive_into(backs[k]);
            if (it == 0 && !(backs[k] == set[k])) {
                std::fprintf(stderr, "round trip changed message %s\n", set[k].spec().name.c_str());
                return 1;
            }
        }
        if (it >= 5)
            times.push_back(std::chrono::duration<double>(clk::now() - t0).count());
    }
    int st = 0;
    waitpid(child, &st, 0);

    // Baseline in the same run: memcpy of the same bytes (source and destination distinct).
    std::vector<char> src(bytes, 1), dst(bytes);
    std::vector<double> copies;
    for (int it = 0; it < iterations; ++it) {
        src[static_cast<size_t>(it) % bytes] = static_cast<char>(it);
        auto t0 = clk::now();
        std::memcpy(dst.data(), src.data(), bytes);
        copies.push_back(std::chrono::duration<double>(clk::now() - t0).count());
        if (dst[static_cast<size_t>(it) % bytes] != static_cast<char>(it))
            return 1;
    }
    auto median = [](std::vector<double> v) {
        std::sort(v.begin(), v.end());
        return v[v.size() / 2];
    };
    double ping_pong = median(times);
    double one_way = ping_pong / 2.0;
    double copy = median(copies);
    std::printf("exchange set: 250x250 fields + 8000 bodies / 16000 circles, %zu payload bytes\n",
                bytes);
    std::printf("  publish + read (one direction, median of %d): %.3f ms\n", iterations,
                one_way * 1e3);
    std::printf("  memcpy of the same bytes (median):            %.3f ms\n", copy * 1e3);
    std::printf("  ratio exchange / memcpy:                      %.2f\n", one_way / copy);
    std::printf("  goal (round trip < 1 ms): %s\n", one_way < 1e-3 ? "met" : "NOT met");
    return 0;
}
