#include "http/bearer_tokens.h"

#include <fmt/format.h>

#include <fstream>
#include <sstream>

#include "common/identifier.h"

namespace tagfleet::http {
namespace {

bool IsVisibleAscii(char c) { return c > ' ' && c < 0x7f; }

// Equal contents in a time that depends on `known`'s length only.
bool ConstantTimeEquals(std::string_view known, std::string_view presented) {
  unsigned diff = known.size() == presented.size() ? 0u : 1u;
  for (size_t i = 0; i < known.size(); ++i) {
    const char p = i < presented.size() ? presented[i] : '\0';
    diff |= static_cast<unsigned char>(known[i] ^ p);
  }
  return diff == 0;
}

}  // namespace

StatusOr<BearerTokens> BearerTokens::Parse(std::string_view text, std::string_view source) {
  BearerTokens tokens;
  size_t line_no = 0;
  while (!text.empty()) {
    const size_t eol = text.find('\n');
    std::string_view line = text.substr(0, eol);
    text = eol == std::string_view::npos ? std::string_view() : text.substr(eol + 1);
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    const size_t first = line.find_first_not_of(" \t");
    if (first == std::string_view::npos || line[first] == '#') continue;
    line = line.substr(first);
    const size_t gap = line.find_first_of(" \t");
    const auto where = [&] { return fmt::format("{}:{}", source, line_no); };
    if (gap == std::string_view::npos) {
      return InvalidArgumentError(where() + ": expected 'NAME TOKEN'");
    }
    const std::string_view name = line.substr(0, gap);
    std::string_view token = line.substr(gap);
    token.remove_prefix(token.find_first_not_of(" \t"));
    while (!token.empty() && (token.back() == ' ' || token.back() == '\t')) token.remove_suffix(1);
    if (!IsValidId(name, IdKind::kClient)) {
      return InvalidArgumentError(where() + ": caller name must be 1-64 of A-Z a-z 0-9 _ . -");
    }
    if (token.size() < kMinTokenChars || token.size() > kMaxTokenChars) {
      return InvalidArgumentError(fmt::format("{}: token of '{}' has {} characters; give {} to {}",
                                              where(), name, token.size(), kMinTokenChars,
                                              kMaxTokenChars));
    }
    for (char c : token) {
      if (!IsVisibleAscii(c)) {
        return InvalidArgumentError(fmt::format(
            "{}: token of '{}' holds a character that is not visible ASCII", where(), name));
      }
    }
    for (const Caller& c : tokens.callers_) {
      if (c.name == name) {
        return InvalidArgumentError(fmt::format("{}: caller '{}' appears twice", where(), name));
      }
      if (c.token == token) {
        return InvalidArgumentError(
            fmt::format("{}: '{}' has the same token as '{}'", where(), name, c.name));
      }
    }
    tokens.callers_.push_back({std::string(name), std::string(token)});
  }
  if (tokens.callers_.empty()) return InvalidArgumentError(fmt::format("{}: no tokens", source));
  return tokens;
}

StatusOr<BearerTokens> BearerTokens::ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return NotFoundError("cannot read token file " + path);
  std::ostringstream text;
  text << in.rdbuf();
  return Parse(text.str(), path);
}

std::optional<std::string> BearerTokens::Authenticate(std::string_view authorization) const {
  constexpr std::string_view kScheme = "Bearer ";
  std::string_view presented;
  if (authorization.size() > kScheme.size() && authorization.substr(0, kScheme.size()) == kScheme) {
    presented = authorization.substr(kScheme.size());
  }
  const Caller* match = nullptr;
  for (const Caller& c : callers_) {
    if (ConstantTimeEquals(c.token, presented) && !presented.empty()) match = &c;
  }
  if (match == nullptr) return std::nullopt;
  return match->name;
}

}  // namespace tagfleet::http
