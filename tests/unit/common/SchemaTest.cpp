// Every config error path by its message, and the reference generated from the declarations.
#include <gtest/gtest.h>

#include "common/Error.hpp"
#include "common/config/CaseFile.hpp"
#include "common/config/Schema.hpp"

using namespace sphdem;
using namespace sphdem::config;

namespace {

struct Wall {
  std::array<double, 2> a{0, 0}, b{1, 0};
};
struct Params {
  double density = 1000;
  int rows = 7;
  bool damping = false;
  std::string kernel = "wendland";
  std::vector<double> loads{50};
  std::vector<Wall> walls;
};

void declare(Schema& s, Params& p) {
  s.real("density", p.density).unit("kg/m^3").positive().doc("Density");
  s.integer("rows", p.rows).min(1).max(1000).doc("Rows of particles");
  s.boolean("damping", p.damping).doc("Local damping on");
  s.choice("kernel", p.kernel, {"wendland", "cubic_spline"}).doc("Kernel");
  s.realList("loads", p.loads).unit("N").minLength(1).doc("Tip loads");
  s.tableList<Wall>("walls", p.walls, [](Schema& w, Wall& x) {
    w.vec2("a", x.a).unit("m").doc("Start").required();
    w.vec2("b", x.b).unit("m").doc("End").required();
  });
}

Params parse(const std::string& toml) {
  Params p;
  Schema s;
  declare(s, p);
  CaseFile::fromString(toml, "case.toml").parse("solid", s);
  return p;
}

std::string errorOf(const std::string& toml) {
  try {
    parse(toml);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "no error";
}

}  // namespace

TEST(Schema, ParsesValuesAndKeepsDefaults) {
  Params p = parse("[solid]\ndensity = 2800\nkernel = \"cubic_spline\"\n"
                   "[[solid.walls]]\na = [0, 1]\nb = [2, 3.5]\n");
  EXPECT_DOUBLE_EQ(p.density, 2800);
  EXPECT_EQ(p.rows, 7);  // default kept
  EXPECT_EQ(p.kernel, "cubic_spline");
  ASSERT_EQ(p.walls.size(), 1u);
  EXPECT_DOUBLE_EQ(p.walls[0].b[1], 3.5);
}

TEST(Schema, UnknownKeySuggestsClosest) {
  std::string e = errorOf("[solid]\ndensty = 2800\n");
  EXPECT_NE(e.find("case.toml:2:1"), std::string::npos) << e;
  EXPECT_NE(e.find("unknown key 'densty'"), std::string::npos) << e;
  EXPECT_NE(e.find("Did you mean 'density'?"), std::string::npos) << e;
}

TEST(Schema, WrongTypeNamesKeyAndValue) {
  std::string e = errorOf("[solid]\ndensity = \"heavy\"\n");
  EXPECT_NE(e.find("'density' must be a number in kg/m^3"), std::string::npos) << e;
  EXPECT_NE(e.find("heavy"), std::string::npos) << e;
  e = errorOf("[solid]\nrows = 2.5\n");
  EXPECT_NE(e.find("'rows' must be an integer"), std::string::npos) << e;
  e = errorOf("[solid]\ndamping = 1\n");
  EXPECT_NE(e.find("'damping' must be true or false"), std::string::npos) << e;
}

TEST(Schema, OutOfRangeStatesBounds) {
  std::string e = errorOf("[solid]\ndensity = -5\n");
  EXPECT_NE(e.find("density = -5 is out of range: it must be > 0 (kg/m^3)"), std::string::npos)
      << e;
  e = errorOf("[solid]\nrows = 5000\n");
  EXPECT_NE(e.find(">= 1, <= 1000"), std::string::npos) << e;
}

TEST(Schema, BadChoiceListsValidNames) {
  std::string e = errorOf("[solid]\nkernel = \"wendlnd\"\n");
  EXPECT_NE(e.find("Allowed: \"wendland\", \"cubic_spline\""), std::string::npos) << e;
  EXPECT_NE(e.find("Did you mean \"wendland\"?"), std::string::npos) << e;
}

TEST(Schema, MissingRequiredKeyInTableList) {
  std::string e = errorOf("[solid]\n[[solid.walls]]\na = [0, 1]\n");
  EXPECT_NE(e.find("[solid.walls #1] missing required key 'b'"), std::string::npos) << e;
}

TEST(Schema, ListLengthChecked) {
  std::string e = errorOf("[solid]\nloads = []\n");
  EXPECT_NE(e.find("needs at least 1 entries"), std::string::npos) << e;
}

TEST(CaseFile, SyntaxErrorHasLineAndColumn) {
  try {
    CaseFile::fromString("[solid]\ndensity = = 3\n", "bad.toml");
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.toml:2:"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("TOML syntax error"), std::string::npos) << e.what();
  }
}

TEST(CaseFile, UnknownSectionAndMissingFile) {
  try {
    CaseFile::fromString("[sold]\n", "x.toml");
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("Did you mean [solid]?"), std::string::npos) << e.what();
  }
  try {
    CaseFile c("/nonexistent/case.toml");
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/case.toml: cannot open"),
              std::string::npos);
  }
  auto c = CaseFile::fromString("[fluid]\n", "y.toml");
  Params p;
  Schema s;
  declare(s, p);
  try {
    c.parse("solid", s);
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("missing section [solid]"), std::string::npos);
  }
}

TEST(Schema, MarkdownReferenceListsEveryKey) {
  Params p;
  Schema s("Solid parameters");
  declare(s, p);
  std::string md = s.markdown("solid");
  for (const char* key : {"density", "rows", "damping", "kernel", "loads", "walls"})
    EXPECT_NE(md.find(std::string("`") + key + "`"), std::string::npos) << key;
  EXPECT_NE(md.find("[[solid.walls]]"), std::string::npos);
  EXPECT_NE(md.find("**required**"), std::string::npos);
  EXPECT_NE(md.find("`1000`"), std::string::npos);  // default of density
}
