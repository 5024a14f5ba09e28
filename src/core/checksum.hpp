// CRC-32 (the IEEE 802.3 / zlib polynomial 0xEDB88320, reflected) of byte
// ranges, for the integrity checks of checkpoint and field files: any error
// burst of up to 32 bits, so any flipped bit or byte, changes it.
#pragma once
#include <cstddef>
#include <cstdint>
#include <string>

namespace osprey {

// CRC of `n` bytes continuing from `crc` (0 to start); crc32("123456789") = 0xCBF43926.
uint32_t crc32(const void* data, size_t n, uint32_t crc = 0);
inline uint32_t crc32(const std::string& s, uint32_t crc = 0) {
  return crc32(s.data(), s.size(), crc);
}

// Eight lower-case hex digits.
std::string hex32(uint32_t v);

}  // namespace osprey
