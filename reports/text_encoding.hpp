#pragma once
// Encoding of text that comes from a results file (names, descriptions, parameter and
// method text, captions) for each place a report puts it. A results file may come from
// anyone; none of these functions lets its text end a string, a line or an element.

#include <string>
#include <string_view>

namespace ctrlsweep::reports {

// Valid UTF-8 with every control character (C0, DEL) a space and every invalid byte
// U+FFFD: safe for a comment line, a data-file header or a terminal.
std::string printable_text(std::string_view text);

// A gnuplot string constant: single-quoted (gnuplot performs no backquote command
// substitution, macro expansion or backslash processing inside single quotes), quotes
// doubled, printable_text() applied (a line break would end the command).
std::string gnuplot_string(std::string_view text);

// Text for HTML element content and double- or single-quoted attribute values.
std::string html_text(std::string_view text);

// Text for Markdown (one paragraph or one table cell): HTML-special characters as
// entities, Markdown punctuation backslash-escaped, line breaks as spaces.
std::string markdown_text(std::string_view text);

}  // namespace ctrlsweep::reports
