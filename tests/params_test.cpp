#include "common/rib/params.h"

#include <gtest/gtest.h>

#include "common/core/diagnostics.h"

namespace reyes {
namespace {

RibRequest make(std::initializer_list<RibValue> vals) {
  RibRequest r;
  r.name = "Test";
  r.loc = {"p.rib", 7};
  r.args = vals;
  return r;
}
RibValue S(const char* s) {
  RibValue v;
  v.kind = RibValue::Kind::String;
  v.string = s;
  return v;
}
RibValue N(std::vector<double> n) {
  RibValue v;
  v.kind = RibValue::Kind::NumberArray;
  v.numbers = std::move(n);
  return v;
}

TEST(ParamDecl, ParsesClassTypeAndArrays) {
  auto d = parse_decl("uniform float[2]");
  ASSERT_TRUE(d);
  EXPECT_EQ(d->cls, StorageClass::Uniform);
  EXPECT_EQ(d->components(), 2);
  d = parse_decl("facevarying color");
  ASSERT_TRUE(d);
  EXPECT_EQ(d->cls, StorageClass::FaceVarying);
  EXPECT_EQ(d->components(), 3);
  EXPECT_EQ(parse_decl("vertex hpoint")->components(), 4);
  EXPECT_FALSE(parse_decl("sometimes float"));
  EXPECT_FALSE(parse_decl("uniform banana"));
}

TEST(ParamList, InlineAndStandardDeclarations) {
  Declarations decls;
  ParamList p = ParamList::parse(make({S("Kd"), N({0.25}), S("varying color mycol"), N({1, 0, 0})}),
                                 0, decls);
  EXPECT_FLOAT_EQ(p.get_float("Kd", 1.0f), 0.25f);
  const Param* c = p.find("mycol");
  ASSERT_NE(c, nullptr);
  EXPECT_EQ(c->decl.cls, StorageClass::Varying);
  EXPECT_EQ(c->decl.type, ParamType::Color);
  EXPECT_EQ(p.find("P"), nullptr);
  EXPECT_FLOAT_EQ(p.get_float("missing", 3.0f), 3.0f);
}

TEST(ParamList, ReportsUnusedParametersOnce) {
  Declarations decls;
  Diagnostics diag;
  diag.set_quiet(true);
  ParamList p = ParamList::parse(make({S("Kd"), N({0.5}), S("Kdd"), N({1})}), 0, decls);
  p.get_float("Kd", 1);
  p.report_unused(diag, {"p.rib", 7}, "Surface");
  p.report_unused(diag, {"p.rib", 7}, "Surface");
  auto w = diag.warnings();
  ASSERT_EQ(w.size(), 1u);
  EXPECT_NE(w[0].find("p.rib:7"), std::string::npos);
  EXPECT_NE(w[0].find("Kdd"), std::string::npos);
}

TEST(ParamList, MalformedPairsAreErrors) {
  Declarations decls;
  EXPECT_THROW(ParamList::parse(make({S("Kd")}), 0, decls), SceneError);
  EXPECT_THROW(ParamList::parse(make({N({1}), N({2})}), 0, decls), SceneError);
  EXPECT_THROW(ParamList::parse(make({S("P"), S("x")}), 0, decls), SceneError);
}

}  // namespace
}  // namespace reyes
