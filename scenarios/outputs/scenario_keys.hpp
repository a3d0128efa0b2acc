// The key paths of a scenario, each written once (beside the run-output
// contract, which names the scenario keys its files hold): the schema's table
// (scenario_schema.cpp) declares each key with its path from here, and the
// loader's checks and messages name keys through these constants, so a key
// is spelled in one place (tools/check_definitions.py checks it).
#pragma once

#include <string>

namespace cddr::scenario::keys {
inline const std::string name = "name";
inline const std::string description = "description";
namespace robot {
  inline const std::string cables = "robot.cables";
  inline const std::string side = "robot.side";
  inline const std::string anchors = "robot.anchors";
  inline const std::string mass = "robot.mass";
  inline const std::string gravity = "robot.gravity";
  inline const std::string external_force = "robot.external_force";
  namespace pulley {
    inline const std::string radius = "robot.pulley.radius";
    inline const std::string inertia = "robot.pulley.inertia";
    inline const std::string damping = "robot.pulley.damping";
    inline const std::string coulomb = "robot.pulley.coulomb";
    inline const std::string coulomb_speed = "robot.pulley.coulomb_speed";
    inline const std::string exit = "robot.pulley.exit";
    inline const std::string wrap = "robot.pulley.wrap";
  }  // namespace pulley
  namespace cable {
    inline const std::string model = "robot.cable.model";
    inline const std::string stiffness_EA = "robot.cable.stiffness_EA";
    inline const std::string damping = "robot.cable.damping";
  }  // namespace cable
  namespace platform {
    inline const std::string inertia = "robot.platform.inertia";
    inline const std::string attachments = "robot.platform.attachments";
  }  // namespace platform
  inline const std::string initial_position = "robot.initial_position";
}  // namespace robot
namespace trajectory {
  inline const std::string type = "trajectory.type";
  inline const std::string center = "trajectory.center";
  inline const std::string radius = "trajectory.radius";
  inline const std::string period = "trajectory.period";
  inline const std::string profile = "trajectory.profile";
  inline const std::string start_angle_deg = "trajectory.start_angle_deg";
  inline const std::string revolutions = "trajectory.revolutions";
  inline const std::string points = "trajectory.points";
  inline const std::string times = "trajectory.times";
  inline const std::string interpolation = "trajectory.interpolation";
  inline const std::string speed_profile = "trajectory.speed_profile";
  inline const std::string max_speed = "trajectory.max_speed";
  inline const std::string max_acceleration = "trajectory.max_acceleration";
  inline const std::string max_jerk = "trajectory.max_jerk";
  inline const std::string blend_radius = "trajectory.blend_radius";
  inline const std::string amplitude = "trajectory.amplitude";
  inline const std::string frequency = "trajectory.frequency";
  inline const std::string phase_deg = "trajectory.phase_deg";
  inline const std::string ramp = "trajectory.ramp";
  inline const std::string duration = "trajectory.duration";
  inline const std::string segments = "trajectory.segments";
  inline const std::string file = "trajectory.file";
  namespace orientation {
    inline const std::string profile = "trajectory.orientation.profile";
    inline const std::string theta0_deg = "trajectory.orientation.theta0_deg";
    inline const std::string amplitude_deg = "trajectory.orientation.amplitude_deg";
  }  // namespace orientation
}  // namespace trajectory
namespace controller {
  inline const std::string law = "controller.law";
  inline const std::string kp = "controller.kp";
  inline const std::string kd = "controller.kd";
  inline const std::string feedforward = "controller.feedforward";
  inline const std::string virtual_input = "controller.virtual_input";
  inline const std::string rate_hz = "controller.rate_hz";
  inline const std::string allocation = "controller.allocation";
  inline const std::string tau_min = "controller.tau_min";
  inline const std::string tau_max = "controller.tau_max";
  inline const std::string encoder_counts = "controller.encoder_counts";
  inline const std::string encoder_noise = "controller.encoder_noise";
  inline const std::string noise_seed = "controller.noise_seed";
  inline const std::string rate_measurement = "controller.rate_measurement";
  inline const std::string gravity_compensation = "controller.gravity_compensation";
}  // namespace controller
namespace allocator {
  inline const std::string method = "allocator.method";
  inline const std::string min_tension = "allocator.min_tension";
  inline const std::string max_tension = "allocator.max_tension";
  inline const std::string ipopt_seed_from_exact = "allocator.ipopt_seed_from_exact";
  inline const std::string anchor_per_step = "allocator.anchor_per_step";
}  // namespace allocator
namespace simulation {
  inline const std::string model = "simulation.model";
  inline const std::string integrator = "simulation.integrator";
  inline const std::string duration = "simulation.duration";
  inline const std::string accuracy = "simulation.accuracy";
  inline const std::string time_step = "simulation.time_step";
  inline const std::string stop_outside = "simulation.stop_outside";
}  // namespace simulation
namespace output {
  inline const std::string sample_hz = "output.sample_hz";
  namespace video {
    inline const std::string enabled = "output.video.enabled";
    inline const std::string fps = "output.video.fps";
    inline const std::string width = "output.video.width";
    inline const std::string height = "output.video.height";
  }  // namespace video
}  // namespace output

}  // namespace cddr::scenario::keys
