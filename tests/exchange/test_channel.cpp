// Channels between real processes: fork() gives a second process with its own address space;
// only the shared-memory segment connects them.
#include "exchange/channel.hpp"
#include "exchange/checksum.hpp"
#include "fill.hpp"

#include <algorithm>
#include <catch2/catch.hpp>
#include <chrono>
#include <csignal>
#include <cstring>
#include <fcntl.h>
#include <semaphore.h>
#include <sys/mman.h>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>

using namespace mush::exchange;

namespace {
std::string unique(const std::string& tag) {
    return "mush.test." + tag + "." + std::to_string(getpid());
}

const std::map<std::string, size_t> dims{{"n_bodies", 50},   {"n_circles", 100}, {"n_walls", 4},
                                         {"n_membrane", 20}, {"ny", 32},         {"nx", 40}};

// Runs `body` in a child process; returns its exit status (0 = the child's checks passed).
template <typename F>
pid_t spawn(F body) {
    pid_t pid = fork();
    if (pid == 0) {
        int rc = 1;
        try {
            rc = body();
        } catch (const std::exception& e) {
            std::fprintf(stderr, "child: %s\n", e.what());
            rc = 3;
        }
        _exit(rc);
    }
    return pid;
}

int wait_status(pid_t pid) {
    int st = 0;
    waitpid(pid, &st, 0);
    return WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
}

// A 1 MiB channel holding one dem_input message of step 5, published by a child writer, and a
// second mapping of its segment (header at 0, payload at 4096) to tamper with behind the
// processes' backs; unmapped when it goes.
struct PublishedSegment {
    Channel channel;
    unsigned char* base = nullptr;
    const size_t total = 4096 + (1 << 20);
    explicit PublishedSegment(const std::string& name) : channel(Channel::create(name, 1 << 20)) {
        pid_t child = spawn([&] {
            Channel w = Channel::open(name, Role::Writer);
            w.publish(filled_message(dem_input(), dims, 5));
            return 0;
        });
        REQUIRE(wait_status(child) == 0);
        int fd = shm_open(("/" + name).c_str(), O_RDWR, 0600);
        REQUIRE(fd >= 0);
        void* m = mmap(nullptr, total, PROT_READ | PROT_WRITE, MAP_SHARED, fd, 0);
        close(fd);
        REQUIRE(m != MAP_FAILED);
        base = static_cast<unsigned char*>(m);
    }
    PublishedSegment(const PublishedSegment&) = delete;
    ~PublishedSegment() {
        if (base)
            munmap(base, total);
    }
};
} // namespace

TEST_CASE("every schema round-trips through a segment between two processes") {
    std::string to_child = unique("rt-a"), to_parent = unique("rt-b");
    Channel a = Channel::create(to_child, 8 << 20);
    Channel b = Channel::create(to_parent, 8 << 20);
    pid_t child = spawn([&] {
        Channel in = Channel::open(to_child, Role::Reader);
        Channel out = Channel::open(to_parent, Role::Writer);
        for (const auto* spec : all_messages()) {
            Message m = in.receive(*spec);
            out.publish(m); // echo exactly what arrived
        }
        return 0;
    });
    Channel out = Channel::open(to_child, Role::Writer);
    Channel in = Channel::open(to_parent, Role::Reader);
    uint64_t seed = 7;
    for (const auto* spec : all_messages()) {
        Message sent = filled_message(*spec, dims, seed++);
        out.publish(sent);
        Message back = in.receive(*spec);
        CHECK(back == sent);
    }
    CHECK(wait_status(child) == 0);
}

TEST_CASE("sequence order holds over 10,000 exchanges") {
    std::string name = unique("seq");
    Channel c = Channel::create(name, 1 << 20);
    const int n = 10000;
    pid_t child = spawn([&] {
        Channel w = Channel::open(name, Role::Writer);
        Message m(dem_input());
        for (int i = 1; i <= n; ++i) {
            m.step = i;
            m.put("body_force", std::vector<double>(8, double(i)), {4, 2});
            m.put("body_torque", std::vector<double>(4, -double(i)), {4});
            w.publish(m);
        }
        return 0;
    });
    Channel r = Channel::open(name, Role::Reader);
    int in_order = 0;
    for (int i = 1; i <= n; ++i) {
        Message m = r.receive(dem_input());
        if (m.step == i && m.f64("body_force")[0] == double(i) && r.last_sequence() == uint64_t(i))
            ++in_order;
    }
    CHECK(in_order == n);
    CHECK(wait_status(child) == 0);
}

TEST_CASE("a writer killed with SIGKILL makes the reader fail clearly within 5 s") {
    std::string name = unique("kill");
    Channel c = Channel::create(name, 1 << 20);
    pid_t child = spawn([&] {
        Channel w = Channel::open(name, Role::Writer);
        w.publish(filled_message(dem_input(), dims, 1));
        pause(); // then wait to be killed
        return 0;
    });
    Channel r = Channel::open(name, Role::Reader);
    (void)r.receive(dem_input());
    kill(child, SIGKILL);
    auto t0 = std::chrono::steady_clock::now();
    std::string msg;
    try {
        (void)r.receive(dem_input(), WaitPolicy{30.0, {}});
    } catch (const ChannelError& e) {
        msg = e.what();
    }
    double dt = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    CHECK(dt < 5.0);
    CHECK(msg.find("writer (pid " + std::to_string(child) + ") died") != std::string::npos);
    CHECK(msg.find(name) != std::string::npos);
    wait_status(child);
}

TEST_CASE("a hung writer (SIGSTOP) is reported after the timeout") {
    std::string name = unique("hang");
    Channel c = Channel::create(name, 1 << 20);
    pid_t child = spawn([&] {
        Channel w = Channel::open(name, Role::Writer);
        w.publish(filled_message(dem_input(), dims, 1));
        for (;;)
            pause();
        return 0;
    });
    Channel r = Channel::open(name, Role::Reader);
    (void)r.receive(dem_input());
    kill(child, SIGSTOP);
    auto t0 = std::chrono::steady_clock::now();
    std::string msg;
    try {
        (void)r.receive(dem_input(), WaitPolicy{1.0, {}});
    } catch (const ChannelError& e) {
        msg = e.what();
    }
    double dt = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    CHECK(dt >= 1.0);
    CHECK(dt < 3.0);
    CHECK(msg.find("hung") != std::string::npos);
    kill(child, SIGKILL);
    kill(child, SIGCONT);
    wait_status(child);
}

TEST_CASE("a corrupted payload is rejected by its checksum") {
    const std::string name = unique("corrupt");
    PublishedSegment seg(name);
    seg.base[4096 + 2000] ^= 0xff; // one byte of the payload flipped behind the writer's back
    Channel r = Channel::open(name, Role::Reader);
    try {
        (void)r.receive(dem_input(), WaitPolicy{2.0, {}});
        FAIL("accepted a corrupted payload");
    } catch (const ChannelError& e) {
        CHECK(std::string(e.what()).find("bad checksum") != std::string::npos);
    }
}

TEST_CASE("a reader that attaches while a message is being published receives it") {
    // The writer stores the sequence, then posts slot_full; a reader opened between the two saw
    // the new sequence with nothing pending and took the message for one it had already read
    // ("message 1 arrived after 1 (out of order)"; found by a review). Emulated here: the slot
    // is taken back (offset 112, docs/exchange.md) while the reader opens, then given again.
    const std::string name = unique("midpublish");
    PublishedSegment seg(name);
    auto* slot_full = reinterpret_cast<sem_t*>(seg.base + 112);
    REQUIRE(sem_trywait(slot_full) == 0);
    Channel r = Channel::open(name, Role::Reader);
    sem_post(slot_full);
    const Message m = r.receive(dem_input(), WaitPolicy{2.0, {}});
    CHECK(m.step == 5);
    CHECK(r.last_sequence() == 1);
}

TEST_CASE("the payload checksum: CRC-32C streams, the instruction and the table agree") {
    // The published check value of CRC-32C (Castagnoli): "123456789" -> 0xE3069283.
    const char* digits = "123456789";
    CHECK((crc32c_update_portable(0xFFFFFFFFu, digits, 9) ^ 0xFFFFFFFFu) == 0xE3069283u);
    // The checksum is part of the channel layout: the CPU's crc32 path and the portable one give
    // the same bits at every length (whole word triples, single words and bytes left over).
    std::vector<unsigned char> buf(5000);
    uint64_t x = 0x243F6A8885A308D3ULL;
    for (auto& b : buf) {
        x = x * 6364136223846793005ULL + 1442695040888963407ULL;
        b = static_cast<unsigned char>(x >> 56);
    }
    for (size_t n : {0, 1, 7, 8, 9, 23, 24, 25, 31, 48, 71, 72, 1000, 4999, 5000})
        CHECK(checksum64(buf.data(), n) == checksum64_portable(buf.data(), n));
    // Every single-bit error in a 600-byte payload changes it, and so does a swap of two words
    // of one stream (24 bytes apart), of two streams (8 bytes apart), and a longer payload of
    // zeros.
    const uint64_t ref = checksum64(buf.data(), 600);
    size_t missed = 0;
    for (size_t bit = 0; bit < 600 * 8; ++bit) {
        buf[bit / 8] ^= static_cast<unsigned char>(1u << (bit % 8));
        missed += checksum64(buf.data(), 600) == ref;
        buf[bit / 8] ^= static_cast<unsigned char>(1u << (bit % 8));
    }
    CHECK(missed == 0);
    for (size_t apart : {8, 24}) {
        std::vector<unsigned char> swapped(buf.begin(), buf.begin() + 600);
        std::swap_ranges(swapped.begin() + 96, swapped.begin() + 104,
                         swapped.begin() + 96 + static_cast<std::ptrdiff_t>(apart));
        CHECK(checksum64(swapped.data(), 600) != ref);
    }
    const std::vector<unsigned char> zeros(64, 0);
    CHECK(checksum64(zeros.data(), 48) != checksum64(zeros.data(), 64));
}

TEST_CASE("a segment of another schema version is refused when opened") {
    std::string name = unique("version");
    Channel c = Channel::create(name, 1 << 16);
    int fd = shm_open(("/" + name).c_str(), O_RDWR, 0600);
    REQUIRE(fd >= 0);
    auto* base =
        static_cast<int64_t*>(mmap(nullptr, 4096, PROT_READ | PROT_WRITE, MAP_SHARED, fd, 0));
    close(fd);
    base[2] = 99; // the header's schema field (offset 16)
    munmap(base, 4096);
    try {
        (void)Channel::open(name, Role::Reader, 1.0);
        FAIL("opened a foreign segment");
    } catch (const ChannelError& e) {
        CHECK(std::string(e.what()).find("schema 99") != std::string::npos);
    }
}

TEST_CASE("a stale segment of a dead creator is cleaned up; a live one is protected") {
    std::string name = unique("stale");
    pid_t child = spawn([&] {
        Channel c = Channel::create(name, 1 << 16);
        _exit(0); // dies without unlinking
        return 0;
    });
    REQUIRE(wait_status(child) == 0);
    Channel again = Channel::create(name, 1 << 16); // replaces the stale one
    CHECK_THROWS_AS(Channel::create(name, 1 << 16), ChannelError);
}
