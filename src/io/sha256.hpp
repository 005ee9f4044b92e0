// SHA-256 (FIPS 180-4), for hashing decoded pixels.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

namespace cardan::io {

// Incremental SHA-256: update() any number of times, then digest() once.
class Sha256 {
 public:
  // allow_hardware: use the x86 SHA extensions when the CPU has them (same digest, faster).
  explicit Sha256(bool allow_hardware = true);
  void update(const void* data, std::size_t size);
  // Finishes and returns the 32-byte digest; the object must not be updated afterwards.
  std::array<std::uint8_t, 32> digest();

 private:
  void blocks(const std::uint8_t* p, std::size_t count);

  std::array<std::uint32_t, 8> h_;
  std::array<std::uint8_t, 64> buffer_{};
  std::size_t buffered_ = 0;
  std::uint64_t length_ = 0;  // bytes so far
  bool hardware_ = false;
};

// True when this CPU has the x86 SHA extensions (SHA-NI) used by Sha256.
bool sha256_hardware_available();

// Lower-case hex of the SHA-256 of `size` bytes.
std::string sha256_hex(const void* data, std::size_t size);
inline std::string sha256_hex(std::string_view s) { return sha256_hex(s.data(), s.size()); }

}  // namespace cardan::io
