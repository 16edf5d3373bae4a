#include "channel.hpp"

#include "checksum.hpp"
#include "fault_injection.hpp"
#include "value_check.hpp"

#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <ctime>
#include <dirent.h>
#include <fcntl.h>
#include <fstream>
#include <mutex>
#include <semaphore.h>
#include <signal.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <thread>
#include <unistd.h>
#include <vector>

namespace mush::exchange {

namespace {
constexpr uint64_t magic_value = 0x3148435855534D4DULL; // "MMUSXCH1" little-endian
constexpr uint32_t layout_version = 2;                  // 2: the CRC-32C checksum (checksum.hpp)
constexpr size_t payload_offset = 4096;

enum State : uint32_t { Open = 0, Closed = 1 };
} // namespace

// The segment header. Plain fixed-size fields so that any language can speak the protocol;
// docs/exchange.md gives the byte offsets.
struct SegmentHeader {
    uint64_t magic;
    uint32_t layout;
    uint32_t reserved0;
    int64_t schema;
    uint64_t capacity; // payload bytes
    std::atomic<uint64_t> sequence;
    uint64_t payload_size;
    uint64_t checksum;
    std::atomic<int32_t> creator_pid;
    std::atomic<int32_t> writer_pid;
    std::atomic<int32_t> reader_pid;
    std::atomic<uint32_t> state;
    double publish_time; // CLOCK_REALTIME of the last publish, s
    char message[32];    // message name of the payload
    sem_t slot_full;
    sem_t slot_free;
    // CLOCK_MONOTONIC (ns) when the creator last showed life; 0: no heartbeat (older writers).
    // Appended after the documented fields, so their offsets are unchanged.
    std::atomic<int64_t> creator_heartbeat_ns;
};
static_assert(sizeof(SegmentHeader) <= payload_offset, "header must fit before the payload");

bool process_alive(pid_t pid) {
    if (pid <= 0)
        return true; // not attached yet: nothing to check
    if (::kill(pid, 0) != 0 && errno == ESRCH)
        return false;
    // A killed child stays a zombie until reaped; it is dead all the same.
    std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
    std::string line;
    if (stat && std::getline(stat, line)) {
        auto close_paren = line.rfind(')');
        if (close_paren != std::string::npos && close_paren + 2 < line.size()) {
            char state = line[close_paren + 2];
            if (state == 'Z' || state == 'X')
                return false;
        }
    }
    return true;
}

namespace {
int64_t monotonic_ns() {
    timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return static_cast<int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

// The segments this process created. Whenever it publishes, receives or waits on any channel it
// stamps the heartbeat of all of them: a peer waiting on one channel then knows the creator is
// alive and responsive even while it waits on another (a stopped creator stamps nothing).
struct CreatedSegments {
    std::mutex lock;
    std::vector<SegmentHeader*> headers;
};
CreatedSegments& created_segments() {
    static CreatedSegments c;
    return c;
}
void beat_created_segments() {
    CreatedSegments& c = created_segments();
    std::lock_guard<std::mutex> g(c.lock);
    if (c.headers.empty())
        return;
    const int64_t now = monotonic_ns();
    for (SegmentHeader* h : c.headers)
        h->creator_heartbeat_ns.store(now, std::memory_order_relaxed);
}

SegmentHeader* header(void* base) {
    return static_cast<SegmentHeader*>(base);
}
std::byte* payload(void* base) {
    return static_cast<std::byte*>(base) + payload_offset;
}

std::string shm_name(const std::string& name) {
    return name.front() == '/' ? name : "/" + name;
}

std::string err(const std::string& what) {
    return what + ": " + std::strerror(errno);
}

double realtime_now() {
    timespec ts;
    clock_gettime(CLOCK_REALTIME, &ts);
    return ts.tv_sec + ts.tv_nsec * 1e-9;
}
} // namespace

Channel::Channel(std::string name, void* base, size_t mapped, Role role, bool owner)
    : name_(std::move(name)), base_(base), mapped_(mapped), role_(role), owner_(owner) {
    if (role_ == Role::Writer)
        header(base_)->writer_pid.store(::getpid());
    if (role_ == Role::Reader)
        header(base_)->reader_pid.store(::getpid());
    last_seq_ = header(base_)->sequence.load();
    if (role_ == Role::Reader) {
        // A reader that attaches late still owes the message waiting in the slot.
        int pending = 0;
        sem_getvalue(&header(base_)->slot_full, &pending);
        if (pending > 0 && last_seq_ > 0)
            --last_seq_;
    }
}

Channel::Channel(Channel&& o) noexcept
    : name_(std::move(o.name_)), base_(o.base_), mapped_(o.mapped_), role_(o.role_),
      owner_(o.owner_), last_seq_(o.last_seq_), received_(o.received_), waited_s_(o.waited_s_) {
    o.base_ = nullptr;
    o.owner_ = false;
}

Channel& Channel::operator=(Channel&& o) noexcept {
    if (this != &o) {
        this->~Channel();
        new (this) Channel(std::move(o));
    }
    return *this;
}

Channel::~Channel() {
    if (!base_)
        return;
    if (owner_) {
        CreatedSegments& c = created_segments();
        std::lock_guard<std::mutex> g(c.lock);
        std::erase(c.headers, header(base_));
    }
    if (owner_) {
        sem_destroy(&header(base_)->slot_full);
        sem_destroy(&header(base_)->slot_free);
    }
    ::munmap(base_, mapped_);
    if (owner_)
        ::shm_unlink(shm_name(name_).c_str());
    base_ = nullptr;
}

Channel Channel::create(const std::string& name, size_t capacity) {
    std::string sname = shm_name(name);
    int fd = ::shm_open(sname.c_str(), O_RDWR | O_CREAT | O_EXCL, 0600);
    if (fd < 0 && errno == EEXIST) {
        // Left over from an earlier run? Remove it only if its creator is gone.
        int old = ::shm_open(sname.c_str(), O_RDWR, 0600);
        pid_t creator = -1;
        if (old >= 0) {
            struct stat st {};
            if (::fstat(old, &st) == 0 &&
                static_cast<size_t>(st.st_size) >= sizeof(SegmentHeader)) {
                void* p = ::mmap(nullptr, sizeof(SegmentHeader), PROT_READ, MAP_SHARED, old, 0);
                if (p != MAP_FAILED) {
                    creator = header(p)->creator_pid.load();
                    ::munmap(p, sizeof(SegmentHeader));
                }
            }
            ::close(old);
        }
        if (creator > 0 && process_alive(creator))
            throw ChannelError("channel '" + name + "' already exists and its creator (pid " +
                               std::to_string(creator) + ") is running");
        ::shm_unlink(sname.c_str());
        fd = ::shm_open(sname.c_str(), O_RDWR | O_CREAT | O_EXCL, 0600);
    }
    if (fd < 0)
        throw ChannelError(err("cannot create shared-memory segment '" + sname + "'"));
    size_t total = payload_offset + capacity;
    if (::ftruncate(fd, static_cast<off_t>(total)) != 0) {
        std::string msg = err("cannot size shared-memory segment '" + sname + "' to " +
                              std::to_string(total) + " bytes");
        ::close(fd);
        ::shm_unlink(sname.c_str());
        throw ChannelError(msg);
    }
    void* base = ::mmap(nullptr, total, PROT_READ | PROT_WRITE, MAP_SHARED, fd, 0);
    ::close(fd);
    if (base == MAP_FAILED) {
        ::shm_unlink(sname.c_str());
        throw ChannelError(err("cannot map shared-memory segment '" + sname + "'"));
    }
    SegmentHeader* h = header(base);
    std::memset(static_cast<void*>(h), 0, sizeof(SegmentHeader));
    h->layout = layout_version;
    h->schema = schema_version;
    h->capacity = capacity;
    h->creator_pid.store(::getpid());
    if (sem_init(&h->slot_full, 1, 0) != 0 || sem_init(&h->slot_free, 1, 1) != 0) {
        ::munmap(base, total);
        ::shm_unlink(sname.c_str());
        throw ChannelError(err("cannot initialise semaphores of '" + sname + "'"));
    }
    h->creator_heartbeat_ns.store(monotonic_ns());
    {
        CreatedSegments& c = created_segments();
        std::lock_guard<std::mutex> g(c.lock);
        c.headers.push_back(h);
    }
    // Magic last: an opener that sees it sees a fully initialised header.
    std::atomic_thread_fence(std::memory_order_release);
    h->magic = magic_value;
    return Channel(name, base, total, Role::Observer, true);
}

Channel Channel::open(const std::string& name, Role role, double timeout_s) {
    std::string sname = shm_name(name);
    auto start = std::chrono::steady_clock::now();
    for (;;) {
        int fd = ::shm_open(sname.c_str(), role == Role::Observer ? O_RDONLY : O_RDWR, 0600);
        if (fd >= 0) {
            struct stat st {};
            if (::fstat(fd, &st) == 0 && static_cast<size_t>(st.st_size) > payload_offset) {
                size_t total = static_cast<size_t>(st.st_size);
                int prot = role == Role::Observer ? PROT_READ : PROT_READ | PROT_WRITE;
                void* base = ::mmap(nullptr, total, prot, MAP_SHARED, fd, 0);
                ::close(fd);
                if (base == MAP_FAILED)
                    throw ChannelError(err("cannot map shared-memory segment '" + sname + "'"));
                SegmentHeader* h = header(base);
                std::atomic_thread_fence(std::memory_order_acquire);
                if (h->magic == magic_value) {
                    if (h->layout != layout_version || h->schema != schema_version) {
                        std::string msg =
                            "channel '" + name + "' speaks layout " + std::to_string(h->layout) +
                            ", schema " + std::to_string(h->schema) +
                            "; this build speaks layout " + std::to_string(layout_version) +
                            ", schema " + std::to_string(schema_version);
                        ::munmap(base, total);
                        throw ChannelError(msg);
                    }
                    if (payload_offset + h->capacity != total) {
                        ::munmap(base, total);
                        throw ChannelError("channel '" + name +
                                           "' has a damaged header (capacity)");
                    }
                    return Channel(name, base, total, role, false);
                }
                ::munmap(base, total);
            } else {
                ::close(fd);
            }
        }
        double waited =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        if (waited > timeout_s)
            throw ChannelError("channel '" + name + "' did not appear within " +
                               std::to_string(timeout_s) + " s (is the coupler running?)");
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
}

size_t Channel::capacity() const {
    return header(base_)->capacity;
}
uint64_t Channel::sequence() const {
    return header(base_)->sequence.load();
}

void Channel::check_header() const {
    const SegmentHeader* h = header(base_);
    if (h->magic != magic_value)
        throw ChannelError("channel '" + name_ + "': header magic is damaged");
    if (h->schema != schema_version)
        throw ChannelError("channel '" + name_ + "': schema version " + std::to_string(h->schema) +
                           ", this build speaks " + std::to_string(schema_version));
}

void Channel::wait_slot(bool want_full, const WaitPolicy& w, const char* what) {
    SegmentHeader* h = header(base_);
    sem_t* sem = want_full ? &h->slot_full : &h->slot_free;
    auto start = std::chrono::steady_clock::now();
    for (;;) {
        beat_created_segments();
        // The 50 ms slice on the monotonic clock: a wall clock set back by X (NTP, by hand)
        // would block the slice for X before the peer is checked again.
        timespec ts;
        clock_gettime(CLOCK_MONOTONIC, &ts);
        ts.tv_nsec += 50'000'000;
        if (ts.tv_nsec >= 1'000'000'000) {
            ts.tv_sec += 1;
            ts.tv_nsec -= 1'000'000'000;
        }
        if (sem_trywait(sem) == 0)
            return;
        double t_block =
            std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch())
                .count();
        int rc = sem_clockwait(sem, CLOCK_MONOTONIC, &ts);
        waited_s_ +=
            std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch())
                .count() -
            t_block;
        if (rc == 0)
            return;
        if (errno != ETIMEDOUT && errno != EINTR)
            throw ChannelError(err("channel '" + name_ + "': waiting for " + what + " failed"));
        pid_t peer = want_full ? h->writer_pid.load() : h->reader_pid.load();
        const char* peer_role = want_full ? "writer" : "reader";
        // The coupler creates every channel: when it is the peer, say so.
        const std::string peer_name = peer == h->creator_pid.load()
                                          ? std::string("coupler (the ") + peer_role + ", pid "
                                          : std::string(peer_role) + " (pid ";
        std::string where =
            "channel '" + name_ + "' (last sequence " + std::to_string(h->sequence.load()) + ")";
        if (h->state.load() == Closed)
            throw ChannelError(where + ": the " + std::string(peer_role) + " closed the channel");
        if (!process_alive(peer))
            throw ChannelError(where + ": the " + peer_name + std::to_string(peer) +
                               ") died while this process waited for " + what);
        if (!process_alive(h->creator_pid.load()))
            throw ChannelError(where + ": the coupler (the channel's creator, pid " +
                               std::to_string(h->creator_pid.load()) +
                               ") died while this process waited for " + what);
        const int64_t beat = h->creator_heartbeat_ns.load(std::memory_order_relaxed);
        if (w.creator_silence_s > 0 && beat > 0 && peer == h->creator_pid.load() &&
            (monotonic_ns() - beat) * 1e-9 > w.creator_silence_s)
            throw ChannelError(where + ": the " + peer_name + std::to_string(peer) +
                               ") has shown no sign of life for " +
                               std::to_string((monotonic_ns() - beat) * 1e-9) + " s while this " +
                               "process waited for " + what + ": it is hung");
        if (w.extra_check)
            w.extra_check();
        double waited =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        if (waited > w.timeout_s)
            throw ChannelError(where + ": waited " + std::to_string(w.timeout_s) + " s for " +
                               what + " from the " +
                               (peer > 0 ? peer_name + std::to_string(peer) + ")" : peer_role) +
                               ": it is hung");
    }
}

void Channel::publish(const Message& m, const WaitPolicy& w) {
    if (role_ != Role::Writer)
        throw std::logic_error("publish on a channel not opened as writer");
    fault_injection_point(m.step); // test hook (MUSH_FAULT_INJECT), see fault_injection.hpp
    check_header();
    wait_slot(false, w, "a free slot");
    SegmentHeader* h = header(base_);
    size_t size = 0;
    try {
        size = m.encode_into(payload(base_), h->capacity);
    } catch (...) {
        sem_post(&h->slot_free); // give the slot back: nothing was published
        throw;
    }
    h->payload_size = size;
    h->checksum = checksum64(payload(base_), size);
    std::snprintf(h->message, sizeof h->message, "%s", m.spec().name.c_str());
    h->publish_time = realtime_now();
    h->sequence.store(h->sequence.load() + 1, std::memory_order_release);
    last_seq_ = h->sequence.load();
    sem_post(&h->slot_full);
}

void Channel::consume_next(const WaitPolicy& w,
                           const std::function<void(const std::byte*, size_t, uint64_t)>& use) {
    if (role_ != Role::Reader)
        throw std::logic_error("receive on a channel not opened as reader");
    check_header();
    wait_slot(true, w, "a message");
    SegmentHeader* h = header(base_);
    // The slot is handed back however `use` ends: the writer never waits on a failed read.
    struct Release {
        sem_t* s;
        ~Release() { sem_post(s); }
    } release{&h->slot_free};
    uint64_t seq = h->sequence.load(std::memory_order_acquire);
    const bool attached_mid_publish = !received_ && seq > 0 && seq == last_seq_;
    if (seq != last_seq_ + 1 && !attached_mid_publish)
        throw ChannelError("channel '" + name_ + "': message " + std::to_string(seq) +
                           " arrived after " + std::to_string(last_seq_) + " (out of order)");
    last_seq_ = seq;
    received_ = true;
    if (h->payload_size > h->capacity)
        throw ChannelError("channel '" + name_ + "': payload size " +
                           std::to_string(h->payload_size) + " exceeds the capacity");
    if (checksum64(payload(base_), h->payload_size) != h->checksum)
        throw ChannelError("channel '" + name_ + "': message " + std::to_string(seq) +
                           " has a bad checksum (corrupted payload)");
    use(payload(base_), h->payload_size, seq);
}

std::vector<std::byte> Channel::receive_image(const WaitPolicy& w) {
    std::vector<std::byte> out;
    consume_next(w, [&](const std::byte* p, size_t n, uint64_t) { out.assign(p, p + n); });
    return out;
}

Message Channel::receive(const MessageSpec& spec, const WaitPolicy& w) {
    Message m(spec);
    receive_into(m, w);
    return m;
}

void Channel::receive_into(Message& out, const WaitPolicy& w) {
    consume_next(w, [&](const std::byte* p, size_t n, uint64_t seq) {
        try {
            Message::decode_into(p, n, out);
            check_values(out);
        } catch (const SchemaError& e) {
            throw ChannelError("channel '" + name_ + "', message " + std::to_string(seq) + ": " +
                               e.what());
        }
    });
}

void Channel::close() {
    if (base_ && role_ != Role::Observer) {
        header(base_)->state.store(Closed);
    }
}

std::vector<std::byte> Channel::snapshot_image() const {
    const SegmentHeader* h = header(base_);
    check_header();
    if (h->sequence.load() == 0)
        throw ChannelError("channel '" + name_ + "' holds no message yet");
    size_t size = h->payload_size;
    if (size > h->capacity)
        throw ChannelError("channel '" + name_ + "': payload size exceeds the capacity");
    std::vector<std::byte> out(payload(base_), payload(base_) + size);
    if (checksum64(out.data(), out.size()) != h->checksum)
        throw ChannelError("channel '" + name_ + "': payload changed while copying or is corrupt");
    return out;
}

void Channel::unlink(const std::string& name) {
    ::shm_unlink(shm_name(name).c_str());
}

int Channel::remove_stale(const std::string& prefix) {
    int removed = 0;
    DIR* dir = ::opendir("/dev/shm");
    if (!dir)
        return 0;
    std::vector<std::string> names;
    while (dirent* e = ::readdir(dir)) {
        std::string n = e->d_name;
        if (n.rfind(prefix, 0) == 0)
            names.push_back(n);
    }
    ::closedir(dir);
    for (const auto& n : names) {
        int fd = ::shm_open(("/" + n).c_str(), O_RDONLY, 0);
        if (fd < 0)
            continue;
        struct stat st {};
        pid_t creator = -1;
        if (::fstat(fd, &st) == 0 && static_cast<size_t>(st.st_size) >= sizeof(SegmentHeader)) {
            void* p = ::mmap(nullptr, sizeof(SegmentHeader), PROT_READ, MAP_SHARED, fd, 0);
            if (p != MAP_FAILED) {
                if (header(p)->magic == magic_value)
                    creator = header(p)->creator_pid.load();
                ::munmap(p, sizeof(SegmentHeader));
            }
        }
        ::close(fd);
        if (creator > 0 && !process_alive(creator)) {
            ::shm_unlink(("/" + n).c_str());
            ++removed;
        }
    }
    return removed;
}

} // namespace mush::exchange
