// The spec's plant block (generator/spec/plant_block.cpp): hostile paths and names are refused
// with the spec's line, before anything is compiled or loaded.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "spec/spec_reader.hpp"

namespace {
namespace fs = std::filesystem;

// A private folder holding a copy of the coin's MJCF and a spec whose plant block is `plant`.
class PlantBlockTest : public ::testing::Test {
 protected:
  void SetUp() override {
    char pattern[] = "/tmp/pcdgen-plant-XXXXXX";
    ASSERT_NE(::mkdtemp(pattern), nullptr);
    dir_ = pattern;
    fs::create_directories(dir_ / "robot" / "mjcf");
    fs::copy_file(PCDGEN_SOURCE_DIR "/systems/mjcf/vertical_coin.xml", dir_ / "robot" / "mjcf" / "coin.xml");
    std::ifstream in(PCDGEN_SOURCE_DIR "/systems/vertical_coin.yaml");
    std::stringstream text;
    text << in.rdbuf();
    base_ = text.str().substr(0, text.str().find("\nplant:") + 1);  // the spec without its plant block
    base_lines_ = static_cast<int>(std::count(base_.begin(), base_.end(), '\n'));
  }
  void TearDown() override { fs::remove_all(dir_); }

  pcdgen::Spec read(const std::string& plant) const {
    return pcdgen::read_spec_text(base_ + plant, (dir_ / "robot" / "spec.yaml").string());
  }
  // The error reading `plant`, or resolving its MJCF, which must be on line base + `line`.
  std::string error_at(const std::string& plant, int line) const {
    try {
      const pcdgen::Spec spec = read(plant);
      if (spec.plant) pcdgen::resolve_plant_mjcf(*spec.plant, spec.file);
    } catch (const pcdgen::SpecError& e) {
      EXPECT_EQ(e.where().line, base_lines_ + line) << e.what();
      return e.message();
    }
    ADD_FAILURE() << "accepted: " << plant;
    return {};
  }

  fs::path dir_;
  std::string base_;
  int base_lines_ = 0;
};

const std::string joints = "  joints: {x: coin_x, y: coin_y, phi: coin_roll, theta: coin_yaw}\n";
const std::string actuators = "  actuators: {u_roll: roll_motor, u_steer: steer_motor}\n";

TEST_F(PlantBlockTest, AGoodBlockIsReadWithItsResolvedPath) {
  const pcdgen::Spec spec = read("plant:\n  mjcf: mjcf/coin.xml\n" + joints + actuators +
                                 "  friction: 0.3\n  slip_geoms: [rim]\n  slip_threshold: 0.02\n");
  ASSERT_TRUE(spec.plant);
  EXPECT_EQ(pcdgen::resolve_plant_mjcf(*spec.plant, (dir_ / "robot" / "spec.yaml").string()),
            fs::canonical(dir_ / "robot" / "mjcf" / "coin.xml").string());
  ASSERT_EQ(spec.plant->joints.size(), 4u);
  EXPECT_EQ(spec.plant->joints[2].coordinate, "phi");
  EXPECT_EQ(spec.plant->joints[2].joint, "coin_roll");
  EXPECT_EQ(spec.plant->joints[2].where.line, base_lines_ + 3);
  EXPECT_EQ(spec.plant->actuators[1].actuator, "steer_motor");
  EXPECT_DOUBLE_EQ(*spec.plant->friction, 0.3);
  EXPECT_DOUBLE_EQ(spec.plant->slip_threshold, 0.02);
}

// A copy of the spec without its MJCF reads (for analysis and the built-in plant); using the plant
// refuses it.
TEST_F(PlantBlockTest, TheMjcfIsResolvedWhenThePlantIsUsed) {
  const pcdgen::Spec spec = read("plant:\n  mjcf: mjcf/missing.xml\n" + joints + actuators);
  ASSERT_TRUE(spec.plant);
  EXPECT_THROW(pcdgen::resolve_plant_mjcf(*spec.plant, spec.file), pcdgen::SpecError);
}

TEST_F(PlantBlockTest, PathsThatLeaveTheSpecsFolderAreRefused) {
  EXPECT_NE(error_at("plant:\n  mjcf: /etc/passwd\n" + joints + actuators, 2).find("not absolute"), std::string::npos);
  EXPECT_NE(error_at("plant:\n  mjcf: ../robot/mjcf/coin.xml\n" + joints + actuators, 2).find("'..'"),
            std::string::npos);
  // A symbolic link inside the folder that points out of it.
  fs::copy_file(dir_ / "robot" / "mjcf" / "coin.xml", dir_ / "outside.xml");
  fs::create_symlink(dir_ / "outside.xml", dir_ / "robot" / "link.xml");
  EXPECT_NE(error_at("plant:\n  mjcf: link.xml\n" + joints + actuators, 2).find("outside the spec's folder"),
            std::string::npos);
  EXPECT_NE(error_at("plant:\n  mjcf: mjcf/missing.xml\n" + joints + actuators, 2).find("cannot open"),
            std::string::npos);
  EXPECT_NE(error_at("plant:\n  mjcf: mjcf\n" + joints + actuators, 2).find("not a regular file"), std::string::npos);
  EXPECT_NE(error_at("plant:\n  mjcf: \"mjcf/coin.xml\\n\"\n" + joints + actuators, 2).find("character"),
            std::string::npos);
  EXPECT_NE(error_at("plant:\n  mjcf: \"$(touch x).xml\"\n" + joints + actuators, 2).find("character"),
            std::string::npos);
}

TEST_F(PlantBlockTest, NamesMustBeTheSpecsAndMjcfIdentifiers) {
  const std::string path = "plant:\n  mjcf: mjcf/coin.xml\n";
  EXPECT_NE(error_at(path + "  joints: {x: coin_x, y: coin_y, psi: coin_roll, theta: coin_yaw}\n" + actuators, 3)
                .find("no coordinate"),
            std::string::npos);
  EXPECT_NE(error_at(path + "  joints: {x: coin_x, y: coin_y, phi: \"coin roll\", theta: coin_yaw}\n" + actuators, 3)
                .find("not accepted"),
            std::string::npos);
  EXPECT_NE(error_at(path + "  joints: {x: coin_x, y: coin_y, phi: \"a\\\";b\", theta: coin_yaw}\n" + actuators, 3)
                .find("not accepted"),
            std::string::npos);
  EXPECT_NE(error_at(path + "  joints: {x: coin_x, y: coin_y, phi: coin_x, theta: coin_yaw}\n" + actuators, 3)
                .find("mapped twice"),
            std::string::npos);
  EXPECT_NE(
      error_at(path + "  joints: {x: coin_x, y: coin_y, phi: coin_roll}\n" + actuators, 3).find("3 of the spec's 4"),
      std::string::npos);
  EXPECT_NE(error_at(path + joints + "  actuators: {u_roll: roll_motor, u_push: steer_motor}\n", 4).find("no input"),
            std::string::npos);
  EXPECT_NE(error_at(path + joints + actuators + "  frictoin: 0.8\n", 5).find("unknown key"), std::string::npos);
  EXPECT_NE(error_at(path + joints + actuators + "  friction: -1\n", 5).find("(0, 10]"), std::string::npos);
  EXPECT_NE(error_at(path + joints + actuators + "  slip_geoms: [\"rim; rm -rf\"]\n", 5).find("not accepted"),
            std::string::npos);
  EXPECT_NE(error_at(path + "  joints: {x: {joint: coin_x, scale: 0}, y: coin_y, phi: coin_roll, theta: coin_yaw}\n" +
                         actuators,
                     3)
                .find("must not be zero"),
            std::string::npos);
}
}  // namespace
