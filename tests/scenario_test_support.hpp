// Shared by the test_scenario sources: parsing with the error captured,
// key-by-key comparison through the schema, and two scenario texts.
#pragma once

#include "describe.hpp"
#include "paper.hpp"
#include "scenario.hpp"
#include "scenario_schema.hpp"
#include "scenario_text.hpp"
#include "run_files.hpp"

#include "fuzz/overrides_input.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "choice_overrides.hpp"
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <typeinfo>
#include <type_traits>
#include <optional>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <initializer_list>
#include <limits>
#include <map>
#include <random>
#include <string>
#include <vector>

namespace scenario_test {

using Point = cddr::Vec2;
using cddr::scenario::Scenario;
using cddr::scenario::ScenarioError;
using cddr::scenario::toYaml;
using ::testing::HasSubstr;
using ::testing::Not;

inline const double kInf = std::numeric_limits<double>::infinity();

/// A choice's name as the file writes it (choices.hpp), for comparisons
/// with the text of a scenario.
template <class E>
inline std::string nameOf(E value) {
  namespace sc = cddr::scenario;
  if constexpr (std::is_same_v<E, cddr::CableModel>) return sc::choiceName(sc::cableModels(), "", value);
  if constexpr (std::is_same_v<E, cddr::TrajectoryType>) return sc::choiceName(sc::trajectoryTypes(), "", value);
  if constexpr (std::is_same_v<E, cddr::CircleProfile>) return sc::choiceName(sc::circleProfiles(), "", value);
  if constexpr (std::is_same_v<E, cddr::ControlLaw>) return sc::choiceName(sc::controlLaws(), "", value);
  if constexpr (std::is_same_v<E, cddr::VirtualInput>) return sc::choiceName(sc::virtualInputs(), "", value);
  if constexpr (std::is_same_v<E, cddr::AllocatorMethod>) return sc::choiceName(sc::allocatorMethods(), "", value);
  if constexpr (std::is_same_v<E, cddr::PlantModel>) return sc::choiceName(sc::plantModels(), "", value);
  if constexpr (std::is_same_v<E, std::optional<cddr::SimbodyIntegrator>>)
    return sc::choiceName(sc::integrators(), "", value);
  if constexpr (std::is_same_v<E, cddr::WaypointInterpolation>)
    return sc::choiceName(sc::waypointInterpolations(), "", value);
  if constexpr (std::is_same_v<E, cddr::Exit>) return sc::choiceName(sc::pulleyExits(), "", value);
  if constexpr (std::is_same_v<E, cddr::Wrap>) return sc::choiceName(sc::pulleyWraps(), "", value);
  if constexpr (std::is_same_v<E, cddr::SpeedProfile>) return sc::choiceName(sc::speedProfiles(), "", value);
  if constexpr (std::is_same_v<E, cddr::Allocation>) return sc::choiceName(sc::allocations(), "", value);
  if constexpr (std::is_same_v<E, cddr::RateMeasurement>) return sc::choiceName(sc::rateMeasurements(), "", value);
  if constexpr (std::is_same_v<E, cddr::OrientationProfile>)
    return sc::choiceName(sc::orientationProfiles(), "", value);
}
inline std::vector<std::string> namesOf(const std::vector<cddr::Wrap>& wraps) {
  std::vector<std::string> out;
  for (cddr::Wrap w : wraps) out.push_back(nameOf(w));
  return out;
}

/// The what() of the ScenarioError that parsing throws; a test failure (and
/// "<no error>") if it does not throw.
inline std::string errorOf(const std::string& yaml, const std::vector<std::string>& overrides = {},
                    const std::string& origin = "case.yaml") {
  try {
    cddr::scenario::parse(yaml, origin, overrides);
  } catch (const ScenarioError& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected a ScenarioError, but this parsed fine:\n" << yaml;
  return "<no error>";
}

/// Every one of `parts` must occur in the error message of `yaml`.
inline void expectError(const std::string& yaml, std::initializer_list<std::string> parts,
                 const std::vector<std::string>& overrides = {}) {
  const std::string msg = errorOf(yaml, overrides);
  for (const std::string& p : parts)
    EXPECT_THAT(msg, HasSubstr(p)) << "scenario text:\n" << yaml;
}

/// Parses or fails the test with the message.
inline Scenario parseOk(const std::string& yaml, const std::vector<std::string>& overrides = {},
                 const std::string& origin = "case.yaml") {
  try {
    return cddr::scenario::parse(yaml, origin, overrides).scenario;
  } catch (const ScenarioError& e) {
    ADD_FAILURE() << "unexpected ScenarioError:\n" << e.what() << "\nfor scenario text:\n" << yaml;
    return Scenario{};
  }
}

/// Key-by-key equality through the schema's own binding: every key's value
/// as the resolved file writes it (the shortest text that reads back to the
/// same double, so equal text is bitwise equality), and the robot the loader
/// resolved (anchors and pulleys) bit for bit.
inline void expectSame(const Scenario& a, const Scenario& b, bool resolved = true) {
  EXPECT_EQ(a.source_file, b.source_file);
  for (const auto& f : cddr::scenario::schema::fields())
    EXPECT_EQ(cddr::scenario::schema::yamlValue(f, a), cddr::scenario::schema::yamlValue(f, b)) << "key " << f.path;
  if (!resolved) return;
  EXPECT_EQ(a.robot.anchors_m, b.robot.anchors_m);
  ASSERT_EQ(a.robot.pulleys.size(), b.robot.pulleys.size());
  for (std::size_t i = 0; i < a.robot.pulleys.size(); ++i) {
    EXPECT_EQ(a.robot.pulleys[i].radius_m, b.robot.pulleys[i].radius_m) << "pulley " << i + 1;
    EXPECT_EQ(a.robot.pulleys[i].wrap, b.robot.pulleys[i].wrap) << "pulley " << i + 1;
  }
}

/// The example in scenario.hpp's comment, verbatim (the shape of the files
/// under scenarios/paper/).
inline const char* const kHeaderExample = R"(robot: {cables: 3, side: 1.0, mass: 1.0, gravity: [0, 0],
        pulley: {radius: 0.05, inertia: 0.0008, damping: 0.01},
        cable: {model: rigid}}
trajectory: {type: circle, center: [0, 0], radius: 0.2165, period: 1.0,
             profile: bang_bang}
controller: {kp: 2000, kd: 10, feedforward: true, virtual_input: force,
             rate_hz: 0}
allocator: {method: ipopt, min_tension: 1.0, max_tension: .inf}
simulation: {model: simbody, duration: 1.0, accuracy: 1.0e-6}
output: {sample_hz: 1000}
)";

/// Every key, each with a value different from its default (controller.law
/// has a single allowed value, so it can only be written explicitly).
inline const char* const kEverything = R"(# every key set
name: everything
description: |
  A test scenario.
  Two lines, "quotes" and a colon: here.
robot:
  cables: 4
  side: 2.5
  anchors: [[-0.6, -0.5], [0.6, -0.5], [0.6, 0.5], [-0.6, 0.5]]
  mass: 2.5
  gravity: [0.0, -9.81]
  pulley:
    radius: 0.04
    inertia: 0.0012
    damping: 0.02
  cable:
    model: elastic
    stiffness_EA: 20000
    damping: 5.5
  initial_position: [0.05, -0.02]
trajectory:
  type: hold
  center: [0.1, 0.05]
  radius: 0.15
  period: 2.0
  profile: smooth
  start_angle_deg: 90
  revolutions: 2.5
controller:
  law: pd_feedforward
  kp: 1500
  kd: 20.5
  feedforward: false
  virtual_input: torque
  rate_hz: 500
  gravity_compensation: false
allocator:
  method: exact
  min_tension: 0.5
  max_tension: 50
simulation:
  model: reduced
  duration: 3.0
  accuracy: 1.0e-5
  stop_outside: true
output:
  sample_hz: 250
)";

// ================================================================ defaults

/// The source tree (ctest sets CDDR_SOURCE_DIR).
inline std::string sourceDir() {
  const char* dir = std::getenv("CDDR_SOURCE_DIR");
  return dir ? dir : ".";
}

/// The resolved text of `yaml` reloads to the same scenario, key by key,
/// and writing it again gives the same text (a fixed point).
inline void expectRoundTrip(const std::string& yaml) {
  const Scenario s = parseOk(yaml, {}, "rt/source.yaml");
  const std::string text = toYaml(s);
  SCOPED_TRACE("toYaml gave:\n" + text);
  expectSame(parseOk(text, {}, "rt/source.yaml"), s);
  EXPECT_EQ(toYaml(parseOk(text, {}, "rt/source.yaml")), text);  // a fixed point
}

}  // namespace scenario_test
