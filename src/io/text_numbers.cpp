// SPDX-License-Identifier: BSD-3-Clause
#include "io/text_numbers.hpp"

#include <charconv>

namespace octoray::detail {

namespace {

template <typename T>
std::optional<T> parse_number(std::string_view token) {
  // from_chars rejects the '+' that printf-style writers may emit.
  if (token.size() > 1 && token.front() == '+' && token[1] != '-') token.remove_prefix(1);
  T value{};
  const char* end = token.data() + token.size();
  const auto [stop, error] = std::from_chars(token.data(), end, value);
  // Out-of-range decimal input (1e999) is a malformed number here, not Inf.
  if (error != std::errc() || stop != end || token.empty()) return std::nullopt;
  return value;
}

}  // namespace

std::optional<float> parse_float(std::string_view token) { return parse_number<float>(token); }
std::optional<double> parse_double(std::string_view token) { return parse_number<double>(token); }

void split_fields(std::string_view line, std::vector<std::string_view>& fields) {
  fields.clear();
  std::size_t start = 0;
  while (start < line.size()) {
    start = line.find_first_not_of(" \t\r", start);
    if (start == std::string_view::npos) break;
    std::size_t stop = line.find_first_of(" \t\r", start);
    if (stop == std::string_view::npos) stop = line.size();
    fields.push_back(line.substr(start, stop - start));
    start = stop;
  }
}

std::string text_place(const std::string& name, std::size_t line_number) {
  return name + ":" + std::to_string(line_number) + ": ";
}

std::string escape_bytes(std::string_view bytes) {
  static const char* const kHex = "0123456789abcdef";
  std::string text;
  for (const char c : bytes) {
    const auto byte = static_cast<unsigned char>(c);
    if (byte >= 0x20 && byte < 0x7f && byte != '\\') {
      text += c;
    } else {
      text += "\\x";
      text += kHex[byte >> 4];
      text += kHex[byte & 15];
    }
  }
  return text;
}

std::string quote_token(std::string_view token) {
  constexpr std::size_t kMaxChars = 40;
  // Appended, not `"'" + ...`: GCC 12 warns (-Wrestrict) about a copy that cannot happen there.
  std::string quoted = "'";
  quoted += escape_bytes(token.substr(0, kMaxChars));
  quoted += token.size() > kMaxChars ? "...'" : "'";
  return quoted;
}

}  // namespace octoray::detail
