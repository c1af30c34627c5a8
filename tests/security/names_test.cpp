// Names from the network are bounded and free of control characters; logs escape them.
#include "common/net/names.h"

#include <gtest/gtest.h>

namespace reyes {
namespace {

TEST(Names, LengthAndControlCharacters) {
  EXPECT_EQ(check_name("job name", "frames.rib", kMaxJobNameBytes), "");
  EXPECT_EQ(check_name("job name", "", kMaxJobNameBytes), "");
  EXPECT_EQ(check_name("job name", "caf\xc3\xa9 \xe6\x97\xa5.rib", kMaxJobNameBytes), "");
  EXPECT_EQ(check_name("job name", std::string(1024, 'a'), kMaxJobNameBytes), "");
  std::string long_name = check_name("job name", std::string(1025, 'a'), kMaxJobNameBytes);
  EXPECT_NE(long_name.find("1025 bytes long; at most 1024"), std::string::npos) << long_name;
  EXPECT_LT(long_name.size(), 300u) << "the message must not repeat the whole name";
  for (const char* bad : {"evil\n.tif", "a\rb", "\x1b[31mred", "nul\x01", "del\x7f", "tab\t"}) {
    std::string m = check_name("output name", bad, kMaxOutputNameBytes);
    EXPECT_NE(m.find("control characters"), std::string::npos) << bad;
    EXPECT_FALSE(has_control_chars(m)) << "the message itself must be safe to print: " << m;
  }
  EXPECT_TRUE(has_control_chars(std::string("a\0b", 3)));
  EXPECT_FALSE(has_control_chars("plain name-1_2.tif"));
}

TEST(Names, LogEscape) {
  EXPECT_EQ(log_escape("worker-1"), "worker-1");
  EXPECT_EQ(log_escape("a\nevent=forged"), "a\\x0aevent=forged");
  EXPECT_EQ(log_escape("\x1b[2J"), "\\x1b[2J");
  EXPECT_EQ(log_escape("q\"b\\"), "q\\x22b\\x5c");
  EXPECT_EQ(log_escape("\xc3\xa9"), "\\xc3\\xa9");
  std::string huge(60u << 20, 'x');
  std::string e = log_escape(huge, 100);
  EXPECT_LT(e.size(), 140u);
  EXPECT_NE(e.find("(62914560 bytes)"), std::string::npos) << e;
}

}  // namespace
}  // namespace reyes
