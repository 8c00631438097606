// The CSV's column schema (sim/csv_schema.hpp): one field per header column in order, units from
// the coordinates' and inputs' and the power rule for derived columns, null where unknown.
#include "sim/csv_schema.hpp"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

namespace pcdgen {
namespace {

TEST(CsvSchema, FieldsFollowTheHeaderAndUnitsFollowByPower) {
  // A hopping robot: θb, θl angles (s), the leg length l (r) in m; a torque and a force.
  const CsvColumnUnits units{{"theta_b", "theta_l", "l"}, {"rad", "rad", "m"}, {"tau_w", "f_l"}, {"N m", "N"}, 2};
  const std::string header =
      "t,theta_b,theta_l,l,dtheta_b,dtheta_l,dl,nu_s1,phi_s,kappa_s,V_s,sigma,us1,ur1,tau_theta_b,tau_theta_l,tau_l,"
      "tau_w,f_l,u_cmd_tau_w,u_cmd_f_l,omega_tau_w,omega_f_l,clearance_min";
  const auto schema = nlohmann::json::parse(csv_table_schema(units, header + "\n"));
  const auto& fields = schema.at("fields");
  std::vector<std::string> names;
  for (const auto& f : fields) names.push_back(f.at("name"));
  std::vector<std::string> columns;
  for (std::size_t a = 0, b; a <= header.size(); a = b + 1) {
    b = std::min(header.find(',', a), header.size());
    columns.push_back(header.substr(a, b - a));
  }
  EXPECT_EQ(names, columns);
  std::map<std::string, nlohmann::json> unit;
  for (const auto& f : fields) unit[f.at("name")] = f.at("unit");
  EXPECT_EQ(unit["t"], "s");
  EXPECT_EQ(unit["theta_b"], "rad");
  EXPECT_EQ(unit["dl"], "m/s");
  EXPECT_EQ(unit["dtheta_l"], "rad/s");
  EXPECT_EQ(unit["tau_theta_b"], "N m");  // J/rad
  EXPECT_EQ(unit["tau_l"], "N");          // J/m
  EXPECT_EQ(unit["ur1"], "N");            // the shape control acts on l
  EXPECT_EQ(unit["u_cmd_f_l"], "N");
  EXPECT_EQ(unit["omega_tau_w"], "rad/s");  // W / (N m)
  EXPECT_EQ(unit["omega_f_l"], "m/s");      // W / N
  EXPECT_TRUE(unit["phi_s"].is_null());
  EXPECT_TRUE(unit["us1"].is_null());
  EXPECT_TRUE(unit["clearance_min"].is_null());    // a column it does not know: named, no unit
  EXPECT_EQ(fields.at(11).at("type"), "integer");  // sigma
}

TEST(CsvSchema, UnstatedUnitsStayNull) {
  const CsvColumnUnits units{{"x", "q"}, {"", "furlong"}, {"u"}, {""}, 1};
  const auto schema = nlohmann::json::parse(csv_table_schema(units, "t,x,q,dx,dq,tau_x,tau_q,u,omega_u"));
  std::map<std::string, nlohmann::json> unit;
  for (const auto& f : schema.at("fields")) unit[f.at("name")] = f.at("unit");
  EXPECT_TRUE(unit["x"].is_null());
  EXPECT_TRUE(unit["dx"].is_null());
  EXPECT_EQ(unit["q"], "furlong");
  EXPECT_EQ(unit["dq"], "furlong/s");
  EXPECT_TRUE(unit["tau_q"].is_null());  // no SI rule for a furlong: not guessed
  EXPECT_TRUE(unit["omega_u"].is_null());
  EXPECT_EQ(per_second("kg m"), "(kg m)/s");
}

}  // namespace
}  // namespace pcdgen
