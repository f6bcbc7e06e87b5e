// Encoding of untrusted text for each sink of a report.
#include "reports/text_encoding.hpp"

#include <gtest/gtest.h>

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

TEST(TextEncoding, HtmlAndMarkdownTextCannotOpenAnElementOrATableCell) {
  EXPECT_EQ(html_text("<script>'&\"</script>"), "&lt;script&gt;&#39;&amp;&quot;&lt;/script&gt;");
  EXPECT_EQ(markdown_text("<b>x</b> | *y* [z](u)\nnext"), "&lt;b&gt;x&lt;/b&gt; \\| \\*y\\* \\[z\\]\\(u\\) next");
}

}  // namespace
}  // namespace ctrlsweep::reports
