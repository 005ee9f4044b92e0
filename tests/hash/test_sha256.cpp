// SHA-256 against the FIPS 180-2 / NIST example vectors, and incremental = one-shot.
#include <catch2/catch.hpp>

#include <string>

#include "io/sha256.hpp"

using cardan::io::Sha256;
using cardan::io::sha256_hex;

TEST_CASE("portable SHA-256 matches the FIPS vectors too", "[sha256]") {
  Sha256 s(false);
  s.update("abc", 3);
  auto d = s.digest();
  CHECK(d[0] == 0xba);
  CHECK(d[1] == 0x78);
  CHECK(d[31] == 0xad);
}

TEST_CASE("SHA-256 matches the FIPS 180-2 example vectors", "[sha256]") {
  CHECK(sha256_hex("abc") == "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  CHECK(sha256_hex("") == "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  CHECK(sha256_hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq") ==
        "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
  CHECK(sha256_hex(std::string(1000000, 'a')) ==
        "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
  // Two-block message from FIPS 180-4 examples (896-bit input).
  CHECK(sha256_hex("abcdefghbcdefghicdefghijdefghijkefghijklfghijklmghijklmnhijklmnoijklmnopjklmnopq"
                   "klmnopqrlmnopqrsmnopqrstnopqrstu") ==
        "cf5b16a778af8380036ce59e7b0492370b249b11e8f07a51afac45037afee9d1");
}

TEST_CASE("SHA-256 fed in pieces equals SHA-256 of the whole, with and without SHA-NI",
          "[sha256]") {
  std::string message;
  for (int i = 0; i < 100000; ++i) message += char('a' + i * 7 % 26 + i / 3000);
  const std::string whole = sha256_hex(message);
  INFO("hardware SHA available: " << cardan::io::sha256_hardware_available());
  for (bool hardware : {false, true})
  for (std::size_t piece : {1u, 3u, 55u, 56u, 63u, 64u, 65u, 127u, 999u, 100000u}) {
    Sha256 s(hardware);
    for (std::size_t at = 0; at < message.size(); at += piece) {
      s.update(message.data() + at, std::min(piece, message.size() - at));
    }
    std::string hex;
    for (auto b : s.digest()) {
      static const char* d = "0123456789abcdef";
      hex += d[b >> 4];
      hex += d[b & 15];
    }
    INFO("piece size " << piece << " hardware " << hardware);
    CHECK(hex == whole);
  }
}
