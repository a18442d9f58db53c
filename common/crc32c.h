#ifndef TAGFLEET_COMMON_CRC32C_H_
#define TAGFLEET_COMMON_CRC32C_H_

#include <cstddef>
#include <cstdint>
#include <string_view>

namespace tagfleet {

// CRC-32C (Castagnoli, reflected polynomial 0x82F63B78, init and final xor 0xFFFFFFFF): the
// checksum of every record frame and file header of the fingerprint database and of the agent's
// spool. Uses the SSE4.2 crc32 instruction when the CPU
// has it and a slicing-by-8 table otherwise; both give identical results.
uint32_t Crc32c(const void* data, size_t size);
inline uint32_t Crc32c(std::string_view bytes) { return Crc32c(bytes.data(), bytes.size()); }

// Continues a checksum: Crc32cExtend(Crc32c(a), b) == Crc32c(a + b).
uint32_t Crc32cExtend(uint32_t crc, const void* data, size_t size);

// The portable path alone, so tests can compare it against the hardware path.
uint32_t Crc32cPortable(uint32_t crc, const void* data, size_t size);

}  // namespace tagfleet

#endif  // TAGFLEET_COMMON_CRC32C_H_
