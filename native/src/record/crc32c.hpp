// CRC-32C (Castagnoli, reflected polynomial 0x82F63B78), as used by iSCSI and ext4.
#pragma once

#include <cstddef>
#include <cstdint>

namespace steadyhand::record {

/// Continues a CRC-32C over `size` bytes: crc32c(b, crc32c(a)) == crc32c(a + b).
/// Start with crc = 0. crc32c("123456789") == 0xE3069283.
uint32_t crc32c(const void* data, size_t size, uint32_t crc = 0) noexcept;

}  // namespace steadyhand::record
