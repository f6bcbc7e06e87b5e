// Encoding of untrusted text for each sink of a report.
#include "reports/text_encoding.hpp"

#include <gtest/gtest.h>

#include "reports/csv_field.hpp"

namespace ctrlsweep::reports {
namespace {

TEST(TextEncoding, PrintableTextHasNoControlCharactersAndOnlyValidUtf8) {
  EXPECT_EQ(printable_text("a\nb\rc\td\x1b[31m\x7f"), "a b c d [31m ");
  EXPECT_EQ(printable_text("\xce\xb8 = 1 rad"), "\xce\xb8 = 1 rad");                // theta kept
  EXPECT_EQ(printable_text("x\xff" "y"), "x\xef\xbf\xbdy");                           // stray byte
  EXPECT_EQ(printable_text("\xc0\xaf"), "\xef\xbf\xbd\xef\xbf\xbd");                  // overlong '/'
  EXPECT_EQ(printable_text("\xed\xa0\x80"), "\xef\xbf\xbd\xef\xbf\xbd\xef\xbf\xbd");  // surrogate
  EXPECT_EQ(printable_text("\xe2\x82"), "\xef\xbf\xbd\xef\xbf\xbd");                  // cut sequence
}

TEST(TextEncoding, GnuplotStringsAreSingleQuotedOnOneLine) {
  // Single quotes: gnuplot substitutes backquotes inside double quotes, not inside these.
  EXPECT_EQ(gnuplot_string("k = 1"), "'k = 1'");
  EXPECT_EQ(gnuplot_string("it's"), "'it''s'");
  EXPECT_EQ(gnuplot_string("a\nsystem(\"id\")\n#"), "'a system(\"id\") #'");
  EXPECT_EQ(gnuplot_string("`id` @macro \\n"), "'`id` @macro \\n'");
}

TEST(TextEncoding, EnhancedTextTypesetsControlNotationAndEscapesEverythingElse) {
  // Greek names and their indices (UTF-8: omega U+03C9, zeta U+03B6, theta U+03B8).
  EXPECT_EQ(gnuplot_enhanced_string("w_d (rad/s)"), "'\xcf\x89_{d} (rad/s)'");
  EXPECT_EQ(gnuplot_enhanced_string("theta1 (rad)"), "'\xce\xb8_{1} (rad)'");
  EXPECT_EQ(gnuplot_enhanced_string("zeta=0.2, wn"), "'\xce\xb6=0.2, \xcf\x89_{n}'");
  EXPECT_EQ(gnuplot_enhanced_string("|G(jw)| (dB)"), "'|G(j\xcf\x89)| (dB)'");
  EXPECT_EQ(gnuplot_enhanced_string("log10 a_i"), "'log10 a_{i}'");
  EXPECT_EQ(gnuplot_enhanced_string("w_hat"), "'\xcf\x89\xcc\x82'");
  // Words keep their underscores, numbers their exponent; nothing else is markup.
  EXPECT_EQ(gnuplot_enhanced_string("overshoot_pct 1e-3"), "'overshoot\\_pct 1e-3'");
  EXPECT_EQ(gnuplot_enhanced_string("a^b @c &d ~e {f} \\g"), "'a\\^b \\@c \\&d \\~e \\{f\\} \\\\g'");
  // A text from a results file cannot end the string or the line.
  EXPECT_EQ(gnuplot_enhanced_string("it's\n`id`"), "'it''s `id`'");
}

TEST(TextEncoding, TerminalTextShowsEveryControlCharacterVisibly) {
  // A window title (OSC 2 ... BEL), a cleared screen (CSI 2J), an 8-bit CSI (U+009B).
  EXPECT_EQ(terminal_text("x\x1b]2;pwned\x07\x1b[2Jy"), "x\\x1B]2;pwned\\x07\\x1B[2Jy");
  EXPECT_EQ(terminal_text("a\xc2\x9b" "31m\x7f"), "a\\u009B31m\\x7F");
  EXPECT_EQ(terminal_text("t\tn\nr\r"), "t\\x09n\\x0Ar\\x0D");
  EXPECT_EQ(terminal_text("t\tn\nr\r", true), "t\tn\nr\r");
  EXPECT_EQ(terminal_text("\xce\xb8 ok \xff"), "\xce\xb8 ok \xef\xbf\xbd");  // theta kept; a stray byte U+FFFD
  EXPECT_EQ(terminal_text("\xc2\xa0"), "\xc2\xa0");  // U+00A0 is no control character
}

TEST(TextEncoding, SpreadsheetTextDefusesFormulas) {
  for (const char* formula : {"=1+1", "+1", "-2+3", "@SUM(A1)", "\tx", "\rx"}) {
    EXPECT_EQ(spreadsheet_text(formula), std::string("'") + formula) << formula;
  }
  EXPECT_EQ(spreadsheet_text("didf"), "didf");
  EXPECT_EQ(spreadsheet_text(""), "");
  EXPECT_EQ(csv_text_field("=HYPERLINK(\"http://x\")"), "\"'=HYPERLINK(\"\"http://x\"\")\"");
  EXPECT_EQ(csv_text_field("a\x1b[2Jb"), "a\\x1B[2Jb");
}

TEST(TextEncoding, HtmlAndMarkdownTextCannotOpenAnElementOrATableCell) {
  EXPECT_EQ(html_text("<script>'&\"</script>"), "&lt;script&gt;&#39;&amp;&quot;&lt;/script&gt;");
  EXPECT_EQ(markdown_text("<b>x</b> | *y* [z](u)\nnext"), "&lt;b&gt;x&lt;/b&gt; \\| \\*y\\* \\[z\\]\\(u\\) next");
}

}  // namespace
}  // namespace ctrlsweep::reports
