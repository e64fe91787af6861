#pragma once

// Little-endian integers in byte strings, for the binary formats the engine reads and writes (its checkpoints'
// prologue, zip directories). Callers check the range before reading.

#include <cstddef>
#include <cstdint>
#include <string>

namespace ictus
{

/** The unsigned integer of `bytes` bytes (1..8) at `at`, least significant first. */
inline std::uint64_t readLittleEndian (const std::string& data, std::size_t at, int bytes)
{
    std::uint64_t v = 0;
    for (int i = 0; i < bytes; ++i)
        v |= std::uint64_t (std::uint8_t (data[at + std::size_t (i)])) << (8 * i);
    return v;
}

/** Appends `value` as `bytes` bytes, least significant first. */
inline void appendLittleEndian (std::string& out, std::uint64_t value, int bytes)
{
    for (int i = 0; i < bytes; ++i)
        out += char ((value >> (8 * i)) & 0xff);
}

} // namespace ictus
