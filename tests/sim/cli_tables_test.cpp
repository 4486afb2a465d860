// `softfinger tables`: JSON keys and types, values equal to the sim library's (which the
// paper_tables test checks against the paper), a readable text form, determinism.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "sim/cli_runner.hpp"
#include "softfinger/sim/cli_format.hpp"
#include "softfinger/sim/paper_tables.hpp"

namespace {

using nlohmann::json;
using softfinger::sim::number_from_json;
using softfinger::test::run_softfinger;

// 17 significant digits in the JSON: the command and the library agree to the last bit.
constexpr double kSameValue = 1e-12;

json tables_json() {
  const auto result = run_softfinger({"tables", "--format", "json"});
  EXPECT_EQ(result.exit_code, 0) << result.err;
  EXPECT_EQ(result.err, "");
  return json::parse(result.out);
}

void expect_number_keys(const json& row, std::initializer_list<const char*> keys) {
  for (const char* key : keys) {
    ASSERT_TRUE(row.contains(key)) << key << " missing in " << row.dump();
    EXPECT_TRUE(row.at(key).is_number()) << key << " in " << row.dump();
  }
}

TEST(CliTables, JsonHasTheThreeTablesWithTheirKeys) {
  const json j = tables_json();
  ASSERT_EQ(j.at("table1").size(), 5u);
  ASSERT_EQ(j.at("table2").size(), 3u);
  ASSERT_EQ(j.at("table3").size(), 3u);
  for (const json& row : j.at("table1")) expect_number_keys(row, {"Ck", "paper"});
  for (const json& row : j.at("table2")) {
    expect_number_keys(
        row, {"k", "hemicylinder", "hemisphere", "paper_hemicylinder", "paper_hemisphere"});
  }
  for (const json& row : j.at("table3")) {
    expect_number_keys(row, {"k", "area_ellipse_hemicylinder", "area_ellipse_hemisphere",
                             "area_ni_hemicylinder", "area_ni_hemisphere", "improvement_paper_pct",
                             "improvement_pct", "paper_improvement_pct"});
  }
}

TEST(CliTables, TableOneKRunsOneToInfinityWithInfAsAString) {
  const json rows = tables_json().at("table1");
  const std::vector<double> expected_k{1, 2, 3, 4, INFINITY};
  for (std::size_t i = 0; i < expected_k.size(); ++i) {
    EXPECT_EQ(number_from_json(rows[i].at("k")), expected_k[i]);
  }
  EXPECT_EQ(rows[4].at("k"), "inf");
}

TEST(CliTables, ValuesEqualTheLibrarysTables) {
  const json j = tables_json();
  const auto tables = softfinger::sim::compute_paper_tables();
  for (std::size_t i = 0; i < tables.table1.size(); ++i) {
    EXPECT_NEAR(j["table1"][i]["Ck"].get<double>(), tables.table1[i].ck, kSameValue);
    EXPECT_EQ(j["table1"][i]["paper"].get<double>(), tables.table1[i].paper);
  }
  for (std::size_t i = 0; i < tables.table2.size(); ++i) {
    EXPECT_NEAR(j["table2"][i]["hemicylinder"].get<double>(), tables.table2[i].hemicylinder,
                kSameValue);
    EXPECT_NEAR(j["table2"][i]["hemisphere"].get<double>(), tables.table2[i].hemisphere,
                kSameValue);
  }
  for (std::size_t i = 0; i < tables.table3.size(); ++i) {
    EXPECT_NEAR(j["table3"][i]["area_ni_hemicylinder"].get<double>(),
                tables.table3[i].area_ni_hemicylinder, kSameValue);
    EXPECT_NEAR(j["table3"][i]["improvement_pct"].get<double>(), tables.table3[i].improvement_pct,
                kSameValue);
  }
}

TEST(CliTables, TextHasTitledTablesWithDiffColumns) {
  const auto result = run_softfinger({"tables"});
  EXPECT_EQ(result.exit_code, 0) << result.err;
  for (const char* title : {"Table I", "Table II", "Table III"}) {
    EXPECT_NE(result.out.find(title), std::string::npos) << title;
  }
  std::size_t diff_columns = 0;
  for (std::size_t at = result.out.find("diff"); at != std::string::npos;
       at = result.out.find("diff", at + 1)) {
    ++diff_columns;
  }
  // Table I: 1, Table II: 2 (both shapes), Table III: 2 areas + 1 improvement.
  EXPECT_GE(diff_columns, 6u) << result.out;
  EXPECT_NE(result.out.find("inf"), std::string::npos);
  EXPECT_NE(result.out.find("1.7782"), std::string::npos) << "paper's C_3 column";
}

TEST(CliTables, JsonIsDeterministic) {
  const auto first = run_softfinger({"tables", "--format", "json"});
  const auto second = run_softfinger({"tables", "--format", "json"});
  EXPECT_EQ(first.exit_code, 0);
  EXPECT_EQ(first.out, second.out);
}

}  // namespace
