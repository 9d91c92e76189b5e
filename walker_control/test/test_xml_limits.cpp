// The limits on URDF text before urdfdom parses it, and the limited file reader.
#include <gtest/gtest.h>
#include <walker_ros_utils/temp_dir.h>

#include <sys/stat.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

#include "walker_control/xml_limits.h"

using walker_control::checkUrdfText;
using walker_control::checkXmlText;
using walker_control::kXmlMaxBytes;
using walker_control::readTextFile;
using walker_control::XmlLimits;

namespace {
std::string nested(int depth, const std::string& inside = "") {
  std::string s;
  for (int i = 0; i < depth; ++i) s += "<a>";
  s += inside;
  for (int i = 0; i < depth; ++i) s += "</a>";
  return s;
}

std::string descriptionFile(const std::string& name) {
  const std::string here = __FILE__;  // .../walker_control/test/test_xml_limits.cpp
  return here.substr(0, here.rfind("/walker_control/")) + "/walker_description/urdf/" + name;
}

class TempDir : public walker_ros_utils::TempDir {
 public:
  TempDir() : walker_ros_utils::TempDir("walker_xml_limits") {}
};

void write(const std::string& path, const std::string& text) {
  std::ofstream f(path, std::ios::binary);
  f << text;
}
}  // namespace

TEST(XmlLimits, AcceptsTheWalkersUrdfs) {
  for (const char* name : {"walker.urdf", "walker_uniform.urdf"}) {
    std::string text;
    ASSERT_EQ(readTextFile(descriptionFile(name), kXmlMaxBytes, &text), "") << name;
    EXPECT_GT(text.size(), 1000u);
    EXPECT_EQ(checkXmlText(text), "") << name;
  }
  EXPECT_EQ(checkXmlText("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<!DOCTYPE robot>\n"
                         "<!-- a <comment> -->\n<robot name='w' x=\"a &amp; b &#65; &#x41;\">"
                         "<link name=\"\xC3\xA9\"/>text &lt; <![CDATA[<not a tag>]]></robot>\n"),
            "");
  EXPECT_EQ(checkXmlText("\xEF\xBB\xBF<robot/>"), "");  // a leading byte-order mark
}

TEST(XmlLimits, RefusesDeepNestingWithoutRecursing) {
  EXPECT_EQ(checkXmlText(nested(64)), "");
  EXPECT_EQ(checkXmlText(nested(65)),
            "XML nested 65 deep (at most 64 allowed; level 65 at line 1)");
  // 100000 levels: TinyXML overflows an 8 MiB stack at ~40000; the scan neither recurses nor
  // keeps more than 64 names.
  EXPECT_EQ(checkXmlText(nested(100000)),
            "XML nested 100000 deep (at most 64 allowed; level 65 at line 1)");
  // The depth is reported even when the text is also broken further on.
  EXPECT_EQ(checkXmlText(nested(100).substr(0, 300)).rfind("XML nested 100 deep", 0), 0u);
  XmlLimits shallow;
  shallow.max_depth = 2;
  EXPECT_EQ(checkXmlText("<a><b/></a>", shallow), "");
  EXPECT_NE(checkXmlText("<a><b><c/></b></a>", shallow), "");
}

TEST(XmlLimits, RefusesLargeAndNonText) {
  const std::string big = "<a>" + std::string(kXmlMaxBytes, ' ') + "</a>";
  EXPECT_EQ(checkXmlText(big), std::to_string(big.size()) + " bytes (at most 1048576 allowed)");
  EXPECT_EQ(checkXmlText(std::string("<a>\0</a>", 8)), "a NUL byte at offset 3: not a text file");
  EXPECT_EQ(checkXmlText("<a>\n\x01</a>"), "a control character 0x01 at line 2: not a text file");
  EXPECT_EQ(checkXmlText("<a>\xFF</a>"), "not UTF-8 text (byte 0xff at line 1)");
  EXPECT_EQ(checkXmlText("<a>\xC3</a>"), "not UTF-8 text (byte 0xc3 at line 1)");  // truncated
  EXPECT_NE(checkXmlText("<a>\xED\xA0\x80</a>"), "");                              // a surrogate
  EXPECT_NE(checkXmlText("<a>\xEF\xBB\xBF</a>").find("byte-order mark"), std::string::npos);
  EXPECT_NE(checkXmlText("\xFF\xFE<\0a\0/\0>\0"), "");  // UTF-16
}

// What TinyXML would read differently from a plain tag count, or past the end of the text, is
// refused: each of these would let a naive depth count miss the 100000 levels inside.
TEST(XmlLimits, RefusesWhatTinyXmlReadsDifferently) {
  const std::string deep = nested(100000);
  auto refused = [](const std::string& xml) { return !checkXmlText(xml).empty(); };
  // GetEntity takes "&#" up to the next ';': "&#<!--#65;" is one character to TinyXML.
  EXPECT_TRUE(refused("<r>&#<!--#65;" + deep + "--></r>"));
  EXPECT_TRUE(refused("<r a=\"&#\">" + deep + "#65;\"></r>"));
  // The declaration reads a quoted version value up to its quote, whatever is between.
  EXPECT_TRUE(refused("<?xml foo=\"a version='b\" ?><!-- ' > <r>" + deep + "</r> -->"));
  EXPECT_TRUE(refused("<?xml foo=\"a version=\"?><r>" + deep + "</r>"));
  // Truncated comment, CDATA, attribute value, tag: TinyXML steps past the terminating NUL.
  for (const char* truncated : {"<r><!-- x", "<r><![CDATA[ x", "<r a=\"x", "<r", "<r>"})
    EXPECT_TRUE(refused(truncated)) << truncated;
  // Unquoted values, stray '<', text outside the root, mismatched tags.
  for (const char* bad : {"<r a=1/>", "<r>< a/></r>", "x<r/>", "<r></s>", "<r/></r>", "", "  "})
    EXPECT_TRUE(refused(bad)) << bad;
  // A quoted '/>' or '-->' is part of the value, as TinyXML reads it: these nest.
  EXPECT_EQ(checkXmlText("<a x=\"/>\"><a y='-->'/></a>"), "");
  EXPECT_NE(checkXmlText(nested(1, std::string(65, ' ') + nested(64, "<b c=\"/>\">x</b>")))
                .find("XML nested 66 deep"),
            std::string::npos);
  // Malformed text is named with its line and column.
  EXPECT_EQ(checkXmlText("<robot>\n  <link></joint>\n</robot>"),
            "not well-formed XML at line 2, column 9: </joint> closes <link>");
}

// urdfdom read <mass value="nan"> and "1e999" as a mass of 0 (the loader then said "got 0"):
// the numbers of the links, joints and materials are checked as text first, each refusal naming
// the link or joint, the element, the value, why, and the line.
TEST(XmlLimits, UrdfNumbersAreCheckedBeforeUrdfdomReadsThem) {
  for (const char* name : {"walker.urdf", "walker_uniform.urdf", "walker_identified.urdf"}) {
    std::string text;
    ASSERT_EQ(readTextFile(descriptionFile(name), kXmlMaxBytes, &text), "") << name;
    EXPECT_EQ(checkUrdfText(text), "") << name;
  }
  const auto link = [](const std::string& inside) {
    return "<robot name=\"w\">\n<link name=\"thigh\">\n<inertial>" + inside +
           "</inertial>\n</link>\n</robot>";
  };
  EXPECT_EQ(
      checkUrdfText(link("<mass value=\"2.0\"/><origin xyz=\"0 0 -.2\" rpy=\"+1e0 0 -6.28\"/>")),
      "");
  const struct {
    std::string inside, expected;
  } refused[] = {
      {"<mass value=\"nan\"/>",
       "link 'thigh': <mass value=\"nan\">: 'nan' is not a decimal number"},
      {"<mass value=\"1e999\"/>",
       "link 'thigh': <mass value=\"1e999\">: 1e999 is beyond the range of a double (at most "
       "1.8e308 in magnitude)"},
      {"<mass value=\"-1e999\"/>", "-1e999 is beyond the range of a double"},
      {"<mass value=\"1e-999\"/>",
       "link 'thigh': <mass value=\"1e-999\">: 1e-999 is too small for a double (at least "
       "2.2e-308 in magnitude, or 0)"},
      {"<mass value=\"inf\"/>", "'inf' is not a decimal number"},
      {"<mass value=\"0x10\"/>", "'0x10' is not a decimal number"},
      {"<mass value=\"2 kg\"/>", "'kg' is not a decimal number"},
      {"<mass value=\"&#50;\"/>", "'&#50;' is not a decimal number"},
      {"<mass value=\"\"/>", "link 'thigh': <mass value=\"\">: no number"},
      {"<inertia ixx=\"1\" ixy=\"0\" ixz=\"0\" iyy=\"NaN\" iyz=\"0\" izz=\"1\"/>",
       "link 'thigh': <inertia iyy=\"NaN\">: 'NaN' is not a decimal number"},
      {"<origin xyz=\"0 0 -0.2\" rpy=\"0 1e300 0\"/>",
       "link 'thigh': <origin rpy=\"0 1e300 0\">: 1e300 rad is out of range: allowed [-6.28319, "
       "6.28319] rad (one turn either way)"},
      {"<origin xyz=\"0 nan 0\"/>", "link 'thigh': <origin xyz=\"0 nan 0\">: 'nan' is not"},
  };
  for (const auto& r : refused) {
    const std::string why = checkUrdfText(link(r.inside));
    EXPECT_NE(why.find(r.expected), std::string::npos) << r.inside << ": '" << why << "'";
    EXPECT_EQ(why.substr(why.size() - 8), "(line 3)") << why;
  }
  // Joints and materials the same; a huge value is shown clipped.
  EXPECT_EQ(checkUrdfText("<robot name=\"w\"><joint name=\"inner_knee\" type=\"revolute\">"
                          "<limit lower=\"-nan\" upper=\"1\"/></joint></robot>"),
            "joint 'inner_knee': <limit lower=\"-nan\">: '-nan' is not a decimal number (line 1)");
  EXPECT_EQ(checkUrdfText("<robot name=\"w\"><material name=\"m\"><color rgba=\"1 1 1 " +
                          std::string(100, '9') + "x\"/></material></robot>"),
            "material 'm': <color rgba=\"1 1 1 " + std::string(34, '9') + "...\">: '" +
                std::string(40, '9') + "...' is not a decimal number (line 1)");
  // Outside links, joints and materials (gazebo extensions, plugins) nothing is read as a number.
  EXPECT_EQ(checkUrdfText("<robot name=\"w\"><gazebo><limit lower=\"any\"/></gazebo></robot>"), "");
  // checkXmlText is about the XML only; the text limits come first.
  EXPECT_EQ(checkXmlText(link("<mass value=\"nan\"/>")), "");
  EXPECT_EQ(checkUrdfText(nested(65)), checkXmlText(nested(65)));
  EXPECT_EQ(checkUrdfText("<robot><link name=\"a\"><mass value=\"nan\"/></robot>"),
            checkXmlText("<robot><link name=\"a\"><mass value=\"nan\"/></robot>"));
}

TEST(XmlLimits, ReadsOnlyRegularFilesUpToTheLimit) {
  TempDir dir;
  std::string text = "unchanged";
  // /dev/zero never ends: refused unread (the old reader looped on it, its memory growing).
  EXPECT_EQ(readTextFile("/dev/zero", kXmlMaxBytes, &text),
            "not a regular file (a character device)");
  EXPECT_EQ(text, "");
  EXPECT_EQ(readTextFile("/tmp", kXmlMaxBytes, &text), "not a regular file (a directory)");
  // A FIFO without a writer: refused without opening it (opening would block).
  const std::string fifo = dir.file("fifo");
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_EQ(readTextFile(fifo, kXmlMaxBytes, &text), "not a regular file (a FIFO)");
  EXPECT_EQ(readTextFile(dir.file("missing.urdf"), kXmlMaxBytes, &text),
            "No such file or directory");
  const std::string big = dir.file("big.urdf");
  write(big, std::string(kXmlMaxBytes + 1, ' '));
  EXPECT_EQ(readTextFile(big, kXmlMaxBytes, &text),
            "larger than 1048576 bytes (at most 1048576 allowed)");
  write(big, std::string(kXmlMaxBytes, ' '));  // exactly the limit: read
  EXPECT_EQ(readTextFile(big, kXmlMaxBytes, &text), "");
  EXPECT_EQ(text.size(), kXmlMaxBytes);
  const std::string small = dir.file("small.urdf");
  write(small, "<robot/>");
  EXPECT_EQ(readTextFile(small, 8, &text), "");
  EXPECT_EQ(text, "<robot/>");
  EXPECT_EQ(readTextFile(small, 7, &text), "larger than 7 bytes (at most 7 allowed)");
}
