// SPDX-License-Identifier: BSD-3-Clause
// Locale-independent number parsing for the text formats (poses, .xyz, ascii PLY).
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace octoray::detail {

/// The whole of `token` as the nearest float (a leading '+', "nan" and "inf" are accepted:
/// readers pass NaN/Inf points on and the Mapper skips them); nothing when it is not a number.
std::optional<float> parse_float(std::string_view token);
std::optional<double> parse_double(std::string_view token);

/// Splits `line` at spaces, tabs and a trailing '\r'; the views point into `line`.
void split_fields(std::string_view line, std::vector<std::string_view>& fields);

/// "name:line: message", the one-line place of an error in a text file.
std::string text_place(const std::string& name, std::size_t line_number);

/// `bytes` with every byte outside printable ASCII (and the backslash) written as \xNN, so
/// a binary file's bytes never reach a terminal raw.
std::string escape_bytes(std::string_view bytes);

/// Quotes a bad token for an error message, escaped and shortened so the message stays one short line.
std::string quote_token(std::string_view token);

}  // namespace octoray::detail
