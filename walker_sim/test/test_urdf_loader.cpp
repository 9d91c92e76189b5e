// The model a URDF describes: Tables 1 and 2, and bad URDFs refused with a message naming the
// link or joint.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <regex>
#include <sstream>

#include "test_support.h"

namespace walker_sim::test {
namespace {
std::string readFile(const std::string& path) {
  std::ifstream f(path);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

// The first occurrence of `from` after `anchor` replaced by `to`.
std::string edit(std::string xml, const std::string& anchor, const std::string& from,
                 const std::string& to) {
  const size_t at = xml.find(anchor);
  EXPECT_NE(at, std::string::npos) << anchor;
  const size_t pos = xml.find(from, at);
  EXPECT_NE(pos, std::string::npos) << from;
  return xml.replace(pos, from.size(), to);
}

// Replaces the <dynamics .../> element of a joint.
std::string withDynamics(std::string urdf, const std::string& joint, const std::string& dynamics) {
  const size_t at = urdf.find("<joint name=\"" + joint + "\"");
  const size_t from = urdf.find("<dynamics", at);
  const size_t to = urdf.find("/>", from);
  EXPECT_TRUE(at != std::string::npos && from != std::string::npos && to != std::string::npos);
  return urdf.replace(from, to + 2 - from, dynamics);
}

std::string refusal(const std::string& xml) {
  try {
    loadWalkerFromUrdfString(xml);
  } catch (const UrdfError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(UrdfLoader, RobotMatchesTable2AfterImprovement) {
  const WalkerParameters p = robotParameters();
  const LegParameters& inner = p.leg(Leg::kInner);
  const LegParameters& outer = p.leg(Leg::kOuter);
  EXPECT_NEAR(inner.thigh.mass_kg, 3.88, 1e-12);
  EXPECT_NEAR(inner.thigh.com_m, 0.0784, 1e-12);
  EXPECT_NEAR(inner.thigh.inertia_kgm2, 0.109, 1e-12);
  EXPECT_NEAR(inner.shank.mass_kg, 1.20, 1e-12);
  EXPECT_NEAR(inner.shank.com_m, 0.192, 1e-12);
  EXPECT_NEAR(inner.shank.inertia_kgm2, 0.0251, 1e-12);
  EXPECT_NEAR(outer.thigh.mass_kg, 4.26, 1e-12);
  EXPECT_NEAR(outer.thigh.com_m, 0.080, 1e-12);
  EXPECT_NEAR(outer.thigh.inertia_kgm2, 0.1411, 1e-12);
  EXPECT_NEAR(outer.shank.mass_kg, 1.29, 1e-12);
  EXPECT_NEAR(outer.shank.com_m, 0.195, 1e-12);
  EXPECT_NEAR(outer.shank.inertia_kgm2, 0.0266, 1e-12);
  for (const LegParameters* leg : {&inner, &outer}) {
    EXPECT_NEAR(leg->thigh.length_m, 0.40, 1e-12);
    EXPECT_NEAR(leg->shank.length_m, 0.40, 1e-12);
    EXPECT_NEAR(leg->knee_offset_rad, 2.0 * kPi / 180.0, 1e-9);
    EXPECT_NEAR(leg->knee_damping_nms, 0.15, 1e-12);
    // Table 2's "thigh and shank" rows: the leg as one body, centre 0.200 m below the hip.
    const double m = leg->mass_kg();
    const double c = (leg->thigh.mass_kg * leg->thigh.com_m +
                      leg->shank.mass_kg * (leg->thigh.length_m + leg->shank.com_m)) /
                     m;
    EXPECT_NEAR(c, 0.200, 5e-4);
  }
  EXPECT_NEAR(inner.mass_kg(), 5.08, 1e-12);
  EXPECT_NEAR(outer.mass_kg(), 5.55, 1e-12);
}

TEST(UrdfLoader, UniformMatchesTable1) {
  const WalkerParameters p = uniformParameters();
  for (Leg leg : {Leg::kInner, Leg::kOuter})
    for (const SegmentParameters* s : {&p.leg(leg).thigh, &p.leg(leg).shank}) {
      EXPECT_NEAR(s->mass_kg, 2.0, 1e-12);
      EXPECT_NEAR(s->length_m, 0.4, 1e-12);
      EXPECT_NEAR(s->com_m, 0.2, 1e-12);
      EXPECT_NEAR(s->inertia_kgm2, 2.0 * 0.16 / 12.0, 1e-9);
    }
  EXPECT_NEAR(p.leg(Leg::kInner).knee_offset_rad, 0.0, 1e-15);
  // Identical to the built-in Table 1 model.
  const WalkerParameters table1 = WalkerParameters::paperUniform();
  EXPECT_NEAR(p.leg(Leg::kOuter).thigh.inertia_kgm2, table1.leg(Leg::kOuter).thigh.inertia_kgm2,
              1e-9);
}

TEST(UrdfLoader, RefusesAMissingLinkOrJoint) {
  const std::string xml = readFile(urdfPath("walker_uniform.urdf"));
  const std::string no_joint =
      std::regex_replace(xml, std::regex("name=\"inner_knee\""), "name=\"renamed_knee\"");
  EXPECT_NE(refusal(no_joint).find("'inner_knee'"), std::string::npos) << refusal(no_joint);
  const std::string no_link =
      std::regex_replace(xml, std::regex("\"outer_right_shank\""), "\"other_shank\"");
  EXPECT_NE(refusal(no_link).find("outer_right_shank"), std::string::npos) << refusal(no_link);
}

TEST(UrdfLoader, RefusesNonPhysicalInertials) {
  const std::string xml = readFile(urdfPath("walker.urdf"));
  const std::string anchor = "<link name=\"inner_shank\">";
  const std::string negative_mass = edit(xml, anchor, "<mass value=\"1.2", "<mass value=\"-1.2");
  EXPECT_NE(refusal(negative_mass).find("link 'inner_shank'"), std::string::npos)
      << refusal(negative_mass);
  EXPECT_NE(refusal(negative_mass).find("mass"), std::string::npos);
  const std::string not_definite = edit(xml, anchor, "iyy=\"", "iyy=\"-");
  EXPECT_NE(refusal(not_definite).find("link 'inner_shank'"), std::string::npos)
      << refusal(not_definite);
  EXPECT_NE(refusal(not_definite).find("positive definite"), std::string::npos)
      << refusal(not_definite);
  const std::string triangle = edit(xml, anchor, "izz=\"", "izz=\"9");
  EXPECT_NE(refusal(triangle).find("triangle inequality"), std::string::npos) << refusal(triangle);
  // Truncated text never reaches urdfdom (TinyXML would read past its end).
  EXPECT_EQ(refusal("<robot"),
            "not well-formed XML at line 1, column 1: start tag <robot not closed");
  EXPECT_EQ(refusal("<robot name=\"w\"/>"),
            "robot description is not a valid URDF (urdfdom could not parse it: No link "
            "elements found in urdf file)");
}

// A robot_description nested 100000 deep overflowed the stack in urdfdom's XML parser (the
// simulator node and the driver crashed with SIGSEGV on it); now it is refused with UrdfError,
// which the nodes report as a fatal error naming the parameter.
TEST(UrdfLoader, RefusesDeepNestingWithoutCrashing) {
  std::string deep = "<robot name=\"w\">";
  for (int i = 0; i < 100000; ++i) deep += "<a>";
  for (int i = 0; i < 100000; ++i) deep += "</a>";
  deep += "</robot>";
  EXPECT_EQ(refusal(deep), "XML nested 100001 deep (at most 64 allowed; level 65 at line 1)");
  // The same levels hidden from a plain tag count behind an entity TinyXML reads up to ';'.
  const std::string hidden = "<robot name=\"w\">&#<!--#65;" + deep + "--></robot>";
  EXPECT_NE(refusal(hidden), "");
  // Within the limit it goes on to urdfdom as before.
  const std::string xml = readFile(urdfPath("walker_uniform.urdf"));
  EXPECT_EQ(
      refusal(edit(xml, "<robot", ">", "><!-- padding: " + std::string(500000, '-') + " -->")), "");
  EXPECT_EQ(refusal(edit(xml, "<robot", ">", "><!--" + std::string(1 << 20, ' ') + "-->")),
            std::to_string(xml.size() + (1 << 20) + 7) + " bytes (at most 1048576 allowed)");
}

TEST(UrdfLoader, RefusesFilesThatAreNotSmallRegularFiles) {
  auto fileRefusal = [](const std::string& path) {
    try {
      loadWalkerFromUrdfFile(path);
    } catch (const UrdfError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  // /dev/zero: the old reader read it forever, its memory growing without limit.
  EXPECT_EQ(fileRefusal("/dev/zero"),
            "URDF file '/dev/zero': not a regular file (a character device)");
  EXPECT_EQ(fileRefusal("/tmp"), "URDF file '/tmp': not a regular file (a directory)");
  EXPECT_EQ(fileRefusal("/nonexistent/walker.urdf"),
            "URDF file '/nonexistent/walker.urdf': No such file or directory");
  char dir[] = "/tmp/walker_urdf_loader_XXXXXX";
  ASSERT_NE(mkdtemp(dir), nullptr);
  const std::string big = std::string(dir) + "/big.urdf";
  {
    const std::string xml = readFile(urdfPath("walker_uniform.urdf"));
    std::ofstream f(big);
    f << edit(xml, "<robot", ">", "><!--" + std::string(2 << 20, ' ') + "-->");
  }
  EXPECT_EQ(fileRefusal(big),
            "URDF file '" + big + "': larger than 1048576 bytes (at most 1048576 allowed)");
  std::remove(big.c_str());
  rmdir(dir);
}

TEST(UrdfLoader, ReadsTheJointsDynamicsAndRefusesBadValuesNamingTheJoint) {
  std::ifstream file(urdfPath("walker.urdf"));
  std::stringstream text;
  text << file.rdbuf();
  const std::string urdf = text.str();
  std::string edited = withDynamics(urdf, "hip", "<dynamics damping=\"0.04\" friction=\"0.07\"/>");
  edited = withDynamics(edited, "inner_knee", "<dynamics damping=\"0.11\" friction=\"0\"/>");
  edited = withDynamics(edited, "outer_knee", "<dynamics damping=\"0.13\"/>");
  const WalkerParameters p = loadWalkerFromUrdfString(edited);
  EXPECT_EQ(p.hip_damping_nms, 0.04);
  EXPECT_EQ(p.hip_friction_nm, 0.07);
  EXPECT_EQ(p.leg(Leg::kInner).knee_damping_nms, 0.11);
  EXPECT_EQ(p.leg(Leg::kOuter).knee_damping_nms, 0.13);
  EXPECT_EQ(p.rotor_inertia_kgm2, 0.0);  // no place in a URDF

  const struct {
    const char *joint, *dynamics, *expected;
  } refused[] = {
      {"hip", "<dynamics damping=\"-0.1\"/>", "joint 'hip': <dynamics damping> must be >= 0"},
      {"hip", "<dynamics friction=\"-1e-3\"/>", "joint 'hip': <dynamics friction> must be >= 0"},
      {"inner_knee", "<dynamics damping=\"-2\"/>", "joint 'inner_knee': <dynamics damping>"},
      {"outer_knee", "<dynamics friction=\"0.2\"/>", "joint 'outer_knee': <dynamics friction>"},
      // A non-numeric value is refused before urdfdom reads it, naming the joint and the value.
      {"hip", "<dynamics friction=\"nan\"/>",
       "joint 'hip': <dynamics friction=\"nan\">: 'nan' is not a decimal number"},
      {"inner_knee", "<dynamics damping=\"inf\"/>",
       "joint 'inner_knee': <dynamics damping=\"inf\">: 'inf' is not a decimal number"},
  };
  for (const auto& r : refused) {
    const std::string why = refusal(withDynamics(urdf, r.joint, r.dynamics));
    EXPECT_NE(why.find(r.expected), std::string::npos) << r.dynamics << ": '" << why << "'";
  }
}

}  // namespace walker_sim::test

namespace walker_sim::test {
namespace {
// The uniform URDF with one attribute of one link or joint (the first `from` after `anchor`)
// replaced.
std::string hostile(const std::string& anchor, const std::string& from, const std::string& to) {
  return edit(readFile(urdfPath("walker_uniform.urdf")), anchor, from, to);
}
const std::string kInnerThigh = "<link name=\"inner_thigh\">";
const std::string kThighInertia = "ixx=\"0.0266666667\" ixy=\"0\" ixz=\"0\" iyy=\"0.0266666667\"";
}  // namespace

// Hostile numbers (issue 16): the old loader took a mass of 1e300 or 1e-300, an inertia of 1e300,
// a thigh of 1e200 m, an inertial rpy of 1e300 and a stopper at -0.49 rad, so that the nodes
// failed later with "state has non-finite entries" or walked a nonsense robot; it read
// "nan" and "1e999" as a mass of 0 ("got 0"). Each is refused by name, with its value.
TEST(UrdfLoader, RefusesImplausibleNumbersNamingTheLinkAndTheValue) {
  const struct {
    std::string urdf, expected;
  } refused[] = {
      {hostile(kInnerThigh, kThighInertia, "ixx=\"1e300\" ixy=\"0\" ixz=\"0\" iyy=\"1e300\""),
       "link 'inner_thigh': inertia ixx 1e+300 kg m^2 is out of range: allowed [-100000, 100000] "
       "kg m^2"},
      {hostile("<joint name=\"inner_knee\"", "xyz=\"0 0 -0.40\"", "xyz=\"0 0 -1e200\""),
       "link 'inner_thigh': length 1e+200 m is out of range: allowed [0.0001, 10] m"},
      {hostile(kInnerThigh, "<mass value=\"2.0\"/>", "<mass value=\"1e300\"/>"),
       "link 'inner_thigh': mass 1e+300 kg is out of range: allowed [0.001, 1000] kg"},
      {hostile(kInnerThigh, "<mass value=\"2.0\"/>", "<mass value=\"1e-300\"/>"),
       "link 'inner_thigh': mass 1e-300 kg is out of range: allowed [0.001, 1000] kg"},
      {hostile(kInnerThigh, "<mass value=\"2.0\"/>", "<mass value=\"nan\"/>"),
       "link 'inner_thigh': <mass value=\"nan\">: 'nan' is not a decimal number (line 171)"},
      {hostile(kInnerThigh, "<mass value=\"2.0\"/>", "<mass value=\"1e999\"/>"),
       "link 'inner_thigh': <mass value=\"1e999\">: 1e999 is beyond the range of a double"},
      {hostile(kInnerThigh, "rpy=\"0 0 0\"", "rpy=\"0 1e300 0\""),
       "link 'inner_thigh': <origin rpy=\"0 1e300 0\">: 1e300 rad is out of range: allowed "
       "[-6.28319, 6.28319] rad (one turn either way) (line 170)"},
      {hostile("<joint name=\"inner_knee\"", "lower=\"0\"", "lower=\"-0.49\""),
       "joint 'inner_knee': <limit lower> (the knee stopper, -phi_off) -0.49 rad is out of range: "
       "allowed [-0.349066, 0.349066] rad"},
      {hostile(kInnerThigh, "<origin xyz=\"0 0 -0.2\"", "<origin xyz=\"0 0 -0.5\""),
       "link 'inner_thigh': centre of mass 0.5 m is out of range: allowed [0, 0.4] m"},
      {hostile(kInnerThigh, "izz=\"0.00133333333\"", "izz=\"1e-320\""),
       "link 'inner_thigh': <inertia izz=\"1e-320\">: 1e-320 is too small for a double"},
  };
  for (const auto& r : refused) {
    const std::string why = refusal(r.urdf);
    EXPECT_NE(why.find(r.expected), std::string::npos)
        << "expected '" << r.expected << "' in '" << why << "'";
  }
}

// The ranges leave every walker of the suite a wide margin.
TEST(UrdfLoader, EveryWalkerOfTheSuiteIsWithinTheRanges) {
  for (const std::string& path :
       {urdfPath("walker.urdf"), urdfPath("walker_uniform.urdf"),
        urdfPath("walker_identified.urdf"),
        std::string(WALKER_URDF_DIR) + "/../../launch/test/data/walker_uniform_hidden.urdf"}) {
    const WalkerParameters p = loadWalkerFromUrdfFile(path);
    for (const LegParameters& leg : p.legs) {
      EXPECT_LT(std::abs(leg.knee_offset_rad), 0.25 * kKneeOffsetRange_rad.max) << path;
      for (const SegmentParameters* s : {&leg.thigh, &leg.shank}) {
        EXPECT_GT(s->mass_kg, 100 * kLinkMassRange_kg.min) << path;
        EXPECT_LT(s->mass_kg, 0.01 * kLinkMassRange_kg.max) << path;
        EXPECT_GT(s->length_m, 100 * kLinkLengthRange_m.min) << path;
        EXPECT_LT(s->length_m, 0.1 * kLinkLengthRange_m.max) << path;
        EXPECT_GT(s->inertia_kgm2, 1e6 * kLinkInertiaRange_kgm2.min) << path;
        EXPECT_LT(s->inertia_kgm2, 1e-3 * kLinkInertiaRange_kgm2.max) << path;
      }
    }
  }
}

// validate() holds every model to the same ranges, whoever built it (the analysis's link changes,
// a fit's candidates), naming the field, the value and the range.
TEST(ModelRanges, ValidateRefusesImplausibleNumbersNamingTheField) {
  const struct {
    void (*set)(WalkerParameters*);
    const char* expected;
  } refused[] = {
      {[](WalkerParameters* p) { p->leg(Leg::kInner).thigh.mass_kg = 1e300; },
       "inner_leg.thigh.mass_kg = 1e+300 kg is out of range: allowed [0.001, 1000] kg"},
      {[](WalkerParameters* p) { p->leg(Leg::kOuter).shank.mass_kg = 1e-300; },
       "outer_leg.shank.mass_kg = 1e-300 kg is out of range: allowed [0.001, 1000] kg"},
      {[](WalkerParameters* p) { p->leg(Leg::kInner).shank.mass_kg = std::nan(""); },
       "inner_leg.shank.mass_kg = nan kg is out of range: allowed [0.001, 1000] kg"},
      {[](WalkerParameters* p) {
         p->leg(Leg::kInner).thigh.length_m = 1e200;
         p->leg(Leg::kInner).thigh.com_m = 0.2;
       },
       "inner_leg.thigh.length_m = 1e+200 m is out of range: allowed [0.0001, 10] m"},
      {[](WalkerParameters* p) { p->leg(Leg::kOuter).thigh.inertia_kgm2 = 1e300; },
       "outer_leg.thigh.inertia_kgm2 = 1e+300 kg m^2 is out of range: allowed [1e-13, 100000] "
       "kg m^2"},
      {[](WalkerParameters* p) { p->leg(Leg::kOuter).knee_offset_rad = 0.49; },
       "outer_leg.knee_offset_rad = 0.49 rad is out of range: allowed [-0.349066, 0.349066] rad"},
  };
  for (const auto& r : refused) {
    WalkerParameters p = WalkerParameters::paperUniform();
    EXPECT_EQ(validate(p), "");
    r.set(&p);
    EXPECT_EQ(validate(p), r.expected);
    EXPECT_THROW(WalkerModel{p}, std::invalid_argument) << r.expected;
  }
}

}  // namespace walker_sim::test
