// Unit tests of the parameter file parser (src/concrete_params.h).

#include "concrete_params.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <string>

using namespace ConcreteDEM;

static std::string write_file(const std::string &name, const std::string &text)
{
  const std::string path = ::testing::TempDir() + name;
  std::ofstream(path) << text;
  return path;
}

static const char *GOOD = "# compression concrete\n# assembly: create_packing ... seed 1\n"
                          "E 30e9\nnu 0.2   # Poisson\nalpha 3\nbeta 2\nchi 1\n\nT 2.8e6\n"
                          "c 10e6\nphi_i 30\nphi_c 20\nzeta 2\n";

TEST(ParameterFile, ReadsAllKeywords)
{
  const auto p = read_parameter_file(write_file("good.concrete", GOOD));
  EXPECT_DOUBLE_EQ(p.value[0], 30e9);
  EXPECT_DOUBLE_EQ(p.value[1], 0.2);
  EXPECT_DOUBLE_EQ(p.value[5], 2.8e6);
  EXPECT_DOUBLE_EQ(p.value[9], 2.0);
}

static std::string error_of(const std::string &text)
{
  try {
    read_parameter_file(write_file("bad.concrete", text));
  } catch (ParameterError &e) {
    return e.what();
  }
  return "no error";
}

TEST(ParameterFile, ErrorsNameFileLineAndKeyword)
{
  std::string bad = GOOD;
  bad.replace(bad.find("zeta 2"), 6, "zeta two");
  EXPECT_NE(error_of(bad).find("bad.concrete:13"), std::string::npos) << error_of(bad);
  EXPECT_NE(error_of(bad).find("zeta"), std::string::npos);

  EXPECT_NE(error_of(std::string(GOOD) + "gama 1.5\n").find("unknown keyword 'gama'"),
            std::string::npos);
  EXPECT_NE(error_of(std::string(GOOD) + "E 31e9\n").find("given twice"), std::string::npos);
  EXPECT_NE(error_of("E 30e9\n").find("missing coefficient(s): nu, alpha"), std::string::npos);
  EXPECT_NE(error_of("E 30e9 40e9\n").find(":1: expected 'keyword value'"), std::string::npos);
  EXPECT_NE(error_of("E 3e400\n").find("not a number"), std::string::npos);
}

TEST(ParameterFile, MissingFile)
{
  EXPECT_THROW(read_parameter_file("/nonexistent/x.concrete"), ParameterError);
}

TEST(ParameterFile, OverridesReplaceOnlyTheGivenKeywords)
{
  MaterialParameters p, o;
  for (int k = 0; k < NREQUIRED; k++) set_parameter(p, parameter_keywords()[k], "1", "file");
  set_parameter(o, "E", "40e9", "pair_coeff");
  apply_overrides(p, o);
  EXPECT_EQ(p.value[0], 40e9);
  for (int k = 1; k < NREQUIRED; k++) EXPECT_EQ(p.value[k], 1.0);
  EXPECT_THROW(set_parameter(o, "E", "50e9", "pair_coeff"), ParameterError);    // twice
}

TEST(ParameterFile, OptionsDefaultToThePapersModel)
{
  const auto p = read_parameter_file(write_file("good.concrete", GOOD));
  EXPECT_EQ(p.value[P_SOFTENING], 0.0);    // linear
  EXPECT_EQ(p.value[P_COHESION_DAMAGE], 0.0);
  EXPECT_EQ(p.value[P_RECLOSE], 0.0);
  EXPECT_EQ(p.value[P_SIGMA_SAT], 0.0);
  // conditions not stated
  EXPECT_LT(p.value[P_GAMMA], 0.0);
  EXPECT_LT(p.value[P_SHEAR_RUPTURE], 0.0);
  EXPECT_LT(p.value[P_ROTATION], 0.0);
  EXPECT_EQ(p.value[P_LINKS_PER_ELEMENT], 0.0);
  EXPECT_FALSE(p.set[P_GAMMA]);
}

TEST(ParameterFile, ReadsOptionsAndConditionsInWords)
{
  const auto p = read_parameter_file(
      write_file("options.concrete",
                 std::string(GOOD) +
                     "softening exponential\ncohesion_damage yes\nreclose no\nsigma_sat 20e6\n"
                     "gamma 1.5\nshear_rupture no\nrotation yes\nlinks_per_element 13.17\n"));
  EXPECT_EQ(p.value[P_SOFTENING], 1.0);
  EXPECT_EQ(p.value[P_COHESION_DAMAGE], 1.0);
  EXPECT_EQ(p.value[P_RECLOSE], 0.0);
  EXPECT_TRUE(p.set[P_RECLOSE]);
  EXPECT_DOUBLE_EQ(p.value[P_SIGMA_SAT], 20e6);
  EXPECT_DOUBLE_EQ(p.value[P_GAMMA], 1.5);
  EXPECT_EQ(p.value[P_SHEAR_RUPTURE], 0.0);
  EXPECT_EQ(p.value[P_ROTATION], 1.0);
  EXPECT_DOUBLE_EQ(p.value[P_LINKS_PER_ELEMENT], 13.17);
}

TEST(ParameterFile, BadWordsNameTheKeywordAndLine)
{
  const std::string e1 = error_of(std::string(GOOD) + "softening parabolic\n");
  EXPECT_NE(e1.find("bad.concrete:14"), std::string::npos) << e1;
  EXPECT_NE(e1.find("'linear', 'exponential' or 'bilinear'"), std::string::npos) << e1;
  const std::string e2 = error_of(std::string(GOOD) + "reclose 1\n");
  EXPECT_NE(e2.find("value of 'reclose'"), std::string::npos) << e2;
  EXPECT_NE(e2.find("'yes' or 'no'"), std::string::npos) << e2;
}

TEST(ParameterFile, CohesionDamageTakesSecant)
{
  const auto p = read_parameter_file(
      write_file("secant.concrete", std::string(GOOD) + "cohesion_damage secant\n"));
  EXPECT_EQ(p.value[P_COHESION_DAMAGE], 2.0);
  const std::string e = error_of(std::string(GOOD) + "cohesion_damage maybe\n");
  EXPECT_NE(e.find("'no', 'yes' or 'secant'"), std::string::npos) << e;
}
