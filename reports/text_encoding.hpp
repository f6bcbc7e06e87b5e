#pragma once
// Encoding of text that comes from a results file (names, descriptions, parameter and
// method text, captions) for each place a report puts it. A results file may come from
// anyone; none of these functions lets its text end a string, a line or an element.

#include <span>
#include <string>
#include <string_view>

namespace ctrlsweep::reports {

// Valid UTF-8 with every control character (C0, DEL) a space and every invalid byte
// U+FFFD: safe for a comment line, a data-file header or a terminal.
std::string printable_text(std::string_view text);

// Text for a terminal: valid UTF-8 (invalid bytes U+FFFD) with every control character
// (C0, DEL and the C1 range U+0080-U+009F, which some terminals obey as escape
// sequences) written visibly as \xHH or \u00HH, so that no text from a file can move the
// cursor, clear the screen or set the window title. `keep_line_breaks`: tab, line feed
// and carriage return pass (a CSV field may hold them, quoted).
std::string terminal_text(std::string_view text, bool keep_line_breaks = false);

// A text cell for a spreadsheet: one that starts with =, +, -, @, tab or carriage return
// (a formula to Excel, LibreOffice and Google Sheets) gets a leading apostrophe, which
// they show as text. Numbers are not text cells: pass only text.
std::string spreadsheet_text(std::string_view text);

// A gnuplot string constant: single-quoted (gnuplot performs no backquote command
// substitution, macro expansion or backslash processing inside single quotes), quotes
// doubled, printable_text() applied (a line break would end the command).
std::string gnuplot_string(std::string_view text);

// A gnuplot string constant for an enhanced-text label, title or key entry: every
// character that enhanced text would interpret (^ _ @ & ~ { } and the backslash) is
// escaped, so a text from a results file prints as written, and only the notation of
// control papers is typeset: Greek names (zeta, tau, theta1, w, w_d, wn, omega, ...) as
// Greek letters with their index as a subscript (theta1 -> theta with subscript 1,
// w_d -> omega with subscript d, a_i -> a with subscript i: a single letter or a Greek
// name before '_'), jw as j omega, a `_hat` suffix as a circumflex. Longer words keep
// their underscores (overshoot_pct). Quoting and printable_text() as gnuplot_string().
std::string gnuplot_enhanced_string(std::string_view text);

// The names gnuplot_enhanced_string typesets as Greek letters, with their UTF-8 letter
// ({"zeta", "ζ"}, ...; "w" and "omega" are both omega).
struct GreekName {
  std::string_view name, letter;
};
std::span<const GreekName> greek_names();

// Text for HTML element content and double- or single-quoted attribute values.
std::string html_text(std::string_view text);

// Text for Markdown (one paragraph or one table cell): HTML-special characters as
// entities, Markdown punctuation backslash-escaped, line breaks as spaces.
std::string markdown_text(std::string_view text);

}  // namespace ctrlsweep::reports
