#include "reports/text_encoding.hpp"

#include <cstdint>

#include <fmt/format.h>
#include <utility>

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

// `text` as valid UTF-8 (an invalid byte U+FFFD), each control character (C0 and DEL:
// its byte; C1, U+0080-U+009F: its code point) given to `control`, which appends what
// stands for it and returns false to keep it as it is.
template <typename Control>
std::string map_controls(std::string_view text, Control control) {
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
    const bool c0 = length == 1 && (c < 0x20 || c == 0x7F);
    const bool c1 = length == 2 && c == 0xC2 && static_cast<std::uint8_t>(text[i + 1]) <= 0x9F;
    if (!((c0 || c1) && control(out, c0 ? c : static_cast<std::uint8_t>(text[i + 1]), c1))) out.append(text.substr(i, length));
    i += length;
  }
  return out;
}

}  // namespace

std::string printable_text(std::string_view text) {
  return map_controls(text, [](std::string& out, std::uint8_t, bool c1) {
    if (c1) return false;  // kept: a terminal in UTF-8 mode shows it as a glyph, or nothing
    out += ' ';
    return true;
  });
}

std::string terminal_text(std::string_view text, bool keep_line_breaks) {
  return map_controls(text, [keep_line_breaks](std::string& out, std::uint8_t code, bool c1) {
    if (!c1 && keep_line_breaks && (code == '\t' || code == '\n' || code == '\r')) return false;
    out += c1 ? fmt::format("\\u{:04X}", code) : fmt::format("\\x{:02X}", code);
    return true;
  });
}

std::string spreadsheet_text(std::string_view text) {
  if (!text.empty() && std::string_view("=+-@\t\r").find(text.front()) != std::string_view::npos) {
    return "'" + std::string(text);
  }
  return std::string(text);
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

constexpr GreekName kGreek[] = {
    {"alpha", "\u03B1"}, {"beta", "\u03B2"},  {"gamma", "\u03B3"}, {"delta", "\u03B4"}, {"epsilon", "\u03B5"},
    {"zeta", "\u03B6"},  {"eta", "\u03B7"},   {"theta", "\u03B8"}, {"kappa", "\u03BA"}, {"lambda", "\u03BB"},
    {"mu", "\u03BC"},    {"nu", "\u03BD"},    {"xi", "\u03BE"},    {"rho", "\u03C1"},   {"sigma", "\u03C3"},
    {"tau", "\u03C4"},   {"phi", "\u03C6"},   {"chi", "\u03C7"},   {"psi", "\u03C8"},   {"omega", "\u03C9"},
    {"w", "\u03C9"},     {"Delta", "\u0394"}, {"Gamma", "\u0393"}, {"Omega", "\u03A9"}, {"Phi", "\u03A6"}};

// The Greek letter a name stands for, or "" when it is not one.
std::string_view greek_letter(std::string_view name) {
  for (const GreekName& g : kGreek) {
    if (g.name == name) return g.letter;
  }
  return {};
}

// One character of literal text in enhanced-text markup (inside a single-quoted string,
// where one backslash escapes the next character).
void append_enhanced_literal(std::string& out, char c) {
  switch (c) {
    case '^': case '_': case '@': case '&': case '~': case '{': case '}': case '\\': out += '\\'; break;
    default: break;
  }
  out += c;
}

bool is_alpha(char c) { return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z'); }
bool is_digit(char c) { return c >= '0' && c <= '9'; }
bool is_word(char c) { return is_alpha(c) || is_digit(c) || c == '_'; }

// An identifier (letters, digits, underscores, starting with a letter) as markup.
std::string enhanced_identifier(std::string_view word) {
  std::string out;
  const auto literal = [&](std::string_view text) {
    for (const char c : text) append_enhanced_literal(out, c);
  };
  const auto subscript = [&](std::string_view index) {
    out += "_{";
    literal(index);
    out += '}';
  };
  if (word == "jw") return "j\u03C9";
  if (word == "wn" || word == "wc") {
    out = "\u03C9";
    subscript(word.substr(1));
    return out;
  }
  // The name before the first '_', and before trailing digits of a Greek name (theta1).
  const std::size_t underscore = word.find('_');
  std::string_view base = word.substr(0, underscore);
  std::string_view digits;
  std::size_t cut = base.size();
  while (cut > 0 && is_digit(base[cut - 1])) --cut;
  if (cut < base.size() && !greek_letter(base.substr(0, cut)).empty()) {
    digits = base.substr(cut);
    base = base.substr(0, cut);
  }
  const std::string_view greek = greek_letter(base);
  const std::string_view index = underscore == std::string_view::npos ? std::string_view() : word.substr(underscore + 1);
  const bool typeset = !greek.empty() || (base.size() == 1 && !index.empty());
  if (!typeset || (!digits.empty() && !index.empty())) {
    literal(word);
    return out;
  }
  if (greek.empty()) {
    literal(base);
  } else {
    out += greek;
  }
  if (index == "hat") {
    out += "\u0302";  // combining circumflex: omega-hat
  } else if (!digits.empty()) {
    subscript(digits);
  } else if (!index.empty()) {
    subscript(index);
  }
  return out;
}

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

std::span<const GreekName> greek_names() { return kGreek; }

std::string gnuplot_enhanced_string(std::string_view text) {
  const std::string printable = printable_text(text);
  const std::string_view t = printable;
  std::string markup;
  for (std::size_t i = 0; i < t.size();) {
    // An identifier starts at a letter that does not continue a word or a number (2e3).
    if (is_alpha(t[i]) && (i == 0 || (!is_word(t[i - 1]) && t[i - 1] != '.'))) {
      std::size_t end = i;
      while (end < t.size() && is_word(t[end])) ++end;
      markup += enhanced_identifier(t.substr(i, end - i));
      i = end;
      continue;
    }
    append_enhanced_literal(markup, t[i]);
    ++i;
  }
  std::string out = "'";
  for (const char c : markup) {
    if (c == '\'') out += '\'';
    out += c;
  }
  return out + "'";
}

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
