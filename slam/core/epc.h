#ifndef TAGFLEET_SLAM_CORE_EPC_H_
#define TAGFLEET_SLAM_CORE_EPC_H_

#include <array>
#include <compare>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <string_view>

namespace tagfleet::slam {

// An EPC-96 tag identifier: 96 bits, written as 24 hexadecimal digits (either case).
class Epc {
 public:
  static constexpr int kHexDigits = 24;

  Epc() = default;
  // Returns nullopt unless `text` is exactly 24 hex digits.
  static std::optional<Epc> Parse(std::string_view text);

  // Canonical form: 24 upper-case hex digits.
  std::string ToString() const;
  const std::array<uint8_t, 12>& bytes() const { return bytes_; }

  auto operator<=>(const Epc&) const = default;

 private:
  std::array<uint8_t, 12> bytes_{};
};

struct EpcHash {
  size_t operator()(const Epc& e) const noexcept;
};

}  // namespace tagfleet::slam

#endif  // TAGFLEET_SLAM_CORE_EPC_H_
