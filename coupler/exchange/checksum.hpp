#pragma once
// The checksum of a channel's payload: three CRC-32C (Castagnoli) streams over interleaved 8-byte
// words, combined with the size into 64 bits. CRC-32C is the integrity check of iSCSI, ext4 and
// Btrfs: every error burst of up to 32 bits within one stream's words is detected, and so are
// all 1-, 2- and 3-bit errors there. Three streams because the CPU's crc32 instruction takes 3
// cycles and issues one per cycle: 8 bytes a cycle, about 1.4 x the multiply-rotate hash of
// layout version 1. It detects corruption (a torn write, a stray store), not tampering.
//
// The value is part of the channel layout (docs/exchange.md): the instruction (SSE4.2, ARMv8
// CRC) and the table-driven fallback give the same bits, so a peer built either way agrees.
#include <cstddef>
#include <cstdint>

namespace mush::exchange {

uint64_t checksum64(const void* data, size_t size);

// CRC-32C of the bytes with no pre- or post-inversion, from `crc` (what one crc32 instruction
// step does, over any length): the portable reference the tests hold the fast path to.
uint32_t crc32c_update_portable(uint32_t crc, const void* data, size_t size);

// checksum64 computed with the portable update only.
uint64_t checksum64_portable(const void* data, size_t size);

} // namespace mush::exchange
