#pragma once
// A channel: one POSIX shared-memory segment carrying messages one way, from one writer process
// to one reader process. Layout: a fixed header (magic, layout and schema version, sequence
// number, payload size, checksum, writer and reader pid, state, two process-shared semaphores),
// then the payload, a complete HDF5 file image. Nothing touches the disk.
//
// Protocol (single slot): the writer waits for `slot_free`, encodes the message into the payload,
// fills the header and posts `slot_full`; the reader waits for `slot_full`, checks magic,
// version, sequence and checksum, decodes in place and posts `slot_free`. Every wait is sliced
// (50 ms) and between slices checks that the peer process is alive and that the peer has not
// closed the channel, and gives up after the timeout: a dead or hung peer is an error within
// seconds, never a hang.
#include "message.hpp"

#include <cstddef>
#include <cstdint>
#include <functional>
#include <stdexcept>
#include <string>
#include <sys/types.h>

namespace mush::exchange {

// The peer died, hung, closed, or the segment is damaged. The message says which and names the
// channel, the peer pid and the last sequence number.
struct ChannelError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

struct WaitPolicy {
    double timeout_s = 10.0;           // a peer silent this long is reported as hung
    std::function<void()> extra_check; // e.g. the coupler's waitpid() on its children; throws
    // > 0: when the peer is the channel's creator (the coupler), a heartbeat older than this is
    // a hang even while `timeout_s` (the long patience for a first message) has not run out.
    // The creator refreshes the heartbeat of all its channels whenever it publishes, receives or
    // waits, so a coupler that waits on a slow component stays alive to the other one.
    double creator_silence_s = 0.0;
};

enum class Role { Writer, Reader, Observer };

struct SegmentHeader;

class Channel {
  public:
    // Creates the segment (the coupler does this). A stale segment of the same name left by a
    // dead creator is removed first; one whose creator lives is an error.
    static Channel create(const std::string& name, size_t capacity_bytes);
    // Attaches to an existing segment as writer or reader, waiting up to `timeout_s` for the
    // creator to make it. An Observer attaches without taking part (for dumps).
    static Channel open(const std::string& name, Role role, double timeout_s = 10.0);

    Channel(Channel&& o) noexcept;
    Channel& operator=(Channel&& o) noexcept;
    Channel(const Channel&) = delete;
    Channel& operator=(const Channel&) = delete;
    ~Channel();

    // Writer side.
    void publish(const Message& m, const WaitPolicy& wait = {});
    // Reader side: the next message, validated against `spec`.
    Message receive(const MessageSpec& spec, const WaitPolicy& wait = {});
    // Same, into `out` (its spec decides what is expected), reusing its storage: use in loops.
    void receive_into(Message& out, const WaitPolicy& wait = {});
    // Reader side, raw: the next payload bytes (checksum verified), for recording and dumps.
    std::vector<std::byte> receive_image(const WaitPolicy& wait = {});
    // Marks the channel closed: a peer waiting on it fails at once with "closed".
    void close();
    // Observer: copy of the last payload in the segment (checksum verified).
    std::vector<std::byte> snapshot_image() const;

    const std::string& name() const { return name_; }
    size_t capacity() const;
    uint64_t sequence() const;                           // newest sequence number in the segment
    uint64_t last_sequence() const { return last_seq_; } // last one this end sent or received
    double waited_s() const { return waited_s_; }        // total time blocked on the peer
    // Removes the segment name (the creator does this at destruction as well).
    static void unlink(const std::string& name);
    // Removes segments named "/mush.*" whose creator process no longer exists; returns how many.
    static int remove_stale(const std::string& prefix = "mush.");

  private:
    Channel(std::string name, void* base, size_t mapped, Role role, bool owner);
    void wait_slot(bool want_full, const WaitPolicy& w, const char* what);
    // Waits for the next message, checks sequence and checksum, lets `use` read it in place.
    void consume_next(const WaitPolicy& w,
                      const std::function<void(const std::byte*, size_t, uint64_t)>& use);
    void check_header() const;

    std::string name_;
    void* base_ = nullptr;
    size_t mapped_ = 0;
    Role role_ = Role::Observer;
    bool owner_ = false;
    uint64_t last_seq_ = 0;
    // A reader that attached while a message was being published (its sequence stored, its
    // slot not yet posted) owes that message though it saw none pending: until it has received
    // one, the sequence it attached at is accepted too.
    bool received_ = false;
    double waited_s_ = 0;
};

// True when `pid` names a live (not zombie) process.
bool process_alive(pid_t pid);

} // namespace mush::exchange
