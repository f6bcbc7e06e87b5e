#include "reports/text_encoding.hpp"

#include <cstdint>

namespace ctrlsweep::reports {
namespace {

// Length of the valid UTF-8 sequence at text[i] (1-4), or 0 when it is not one.
std::size_t utf8_sequence_length(std::string_view text, std::size_t i) {
  const auto byte = [&](std::size_t k) { return static_cast<std::uint8_t>(text[k]); };
  const std::uint8_t lead = byte(i);
  if (lead < 0x80) return 1;
  std::size_t length = 0;
  std::uint32_t code = 0;
  if ((lead & 0xE0) == 0xC0) length = 2, code = lead & 0x1F;
  else if ((lead & 0xF0) == 0xE0) length = 3, code = lead & 0x0F;
  else if ((lead & 0xF8) == 0xF0) length = 4, code = lead & 0x07;
  else return 0;
  if (i + length > text.size()) return 0;
  for (std::size_t k = 1; k < length; ++k) {
    if ((byte(i + k) & 0xC0) != 0x80) return 0;
    code = (code << 6) | (byte(i + k) & 0x3F);
  }
  // Overlong forms, surrogates and values beyond U+10FFFF are not valid UTF-8.
  static constexpr std::uint32_t kSmallest[] = {0, 0, 0x80, 0x800, 0x10000};
  if (code < kSmallest[length] || (code >= 0xD800 && code <= 0xDFFF) || code > 0x10FFFF) return 0;
  return length;
}

}  // namespace

std::string printable_text(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (std::size_t i = 0; i < text.size();) {
    const std::size_t length = utf8_sequence_length(text, i);
    if (length == 0) {
      out += "\xEF\xBF\xBD";  // U+FFFD
      ++i;
      continue;
    }
    const auto c = static_cast<std::uint8_t>(text[i]);
    if (length == 1 && (c < 0x20 || c == 0x7F)) out += ' ';
    else out.append(text.substr(i, length));
    i += length;
  }
  return out;
}

std::string gnuplot_string(std::string_view text) {
  std::string out = "'";
  for (const char c : printable_text(text)) {
    if (c == '\'') out += '\'';
    out += c;
  }
  return out + "'";
}

namespace {

// The entity of an HTML-special character (quotes included when `quotes`), or nullptr.
const char* html_entity(char c, bool quotes) {
  switch (c) {
    case '&': return "&amp;";
    case '<': return "&lt;";
    case '>': return "&gt;";
    case '"': return quotes ? "&quot;" : nullptr;
    case '\'': return quotes ? "&#39;" : nullptr;
    default: return nullptr;
  }
}

}  // namespace

std::string html_text(std::string_view text) {
  std::string out;
  for (const char c : printable_text(text)) {
    const char* entity = html_entity(c, /*quotes=*/true);
    if (entity != nullptr) out += entity;
    else out += c;
  }
  return out;
}

std::string markdown_text(std::string_view text) {
  static constexpr std::string_view kMarkdownPunctuation = "\\`*_[]()#|!~";
  std::string out;
  for (const char c : printable_text(text)) {
    const char* entity = html_entity(c, /*quotes=*/false);
    if (entity != nullptr) {
      out += entity;
      continue;
    }
    if (kMarkdownPunctuation.find(c) != std::string_view::npos) out += '\\';
    out += c;
  }
  return out;
}

}  // namespace ctrlsweep::reports
