#pragma once
// The field lists of the scenario's flat sections (io/field_list.hpp): the reader and the
// resolved writer (io/scenario_read_*.cpp, io/scenario_write.cpp) both go through them, and
// configs/README.md's settings table is generated from them (io/scenario_schema.cpp). Each setting
// is documented here, once (a method's own settings in its io/method_NAME.hpp). Sections with
// structure of their own (/failure's rotors, /initial_state, /cost's yaw-rate reference, the
// airframe's inertia) are read and written by hand beside them and documented in
// io/scenario_schema.cpp; a method's keys of /controller in its io/method_NAME.cpp.
#include "io/field_list.hpp"
#include "io/scenario.hpp"

namespace hexmpc::io::fields {

using model::AirframeParameters;

/// /airframe and /plant (Table 4); the combination is checked by model::Airframe.
inline const std::array kAirframe{
    field<&AirframeParameters::mass>("mass", Range::any, 0, 0, "m [kg]").accepts("number > 0"),
    field<&AirframeParameters::gravity>("gravity", Range::any, 0, 0, "g [m/s^2]").accepts("number > 0"),
    field<&AirframeParameters::arm_length>("arm_length", Range::any, 0, 0, "l [m]").accepts("number > 0"),
    field<&AirframeParameters::rotor_coefficient>("rotor_coefficient", Range::any, 0, 0,
                                                  "k [m], reaction torque per thrust (Eq. 3)")
        .accepts("number > 0"),
    field<&AirframeParameters::drag_coefficient>("drag_coefficient", Range::any, 0, 0,
                                                 "gamma [N m s/rad], D = diag(0, 0, gamma)")
        .accepts("number >= 0"),
    field<&AirframeParameters::u_min>("u_min", Range::any, 0, 0, "thrust lower bound [N] (18)")
        .accepts("number >= 0"),
    field<&AirframeParameters::u_max>("u_max", Range::any, 0, 0,
                                      "thrust upper bound [N]; the paper uses 12 for cases 4-7 (Sec. 4.1)")
        .accepts("number > u_min"),
};

/// /controller: the controller and its sample period; the rest depends on the type (its method's
/// field list, io/method_NAME.hpp).
inline const std::array kController{
    field<&ControllerSection::type, &kControllerTypeNames>("type", "the controller"),
    field<&ControllerSection::dt>("dt", Range::positive, 0, 0, "control sample period [s] (Table 5)"),
};

/// /failure, beside case and stopped_rotors.
inline const std::array kFailure{
    field<&FailureSection::stopped_thrust, &sim::kStoppedThrustNames>(
        "stopped_thrust",
        "what a stopped rotor gives: 0 (simulations) or u_min (the hardware experiment, Sec. 5.1)"),
    field<&FailureSection::time>(
        "time", Range::non_negative, 0, 0,
        "the rotors stop at this time [s] (in flight, Sec. 5); they work before it. It acts "
        "from the first control sample at or after it (thrusts are held over a sample)")
        .accepts("number >= 0, < duration"),
};

/// /simulation, beside integrator, recovery and failure_response.
inline const std::array kSimulation{
    field<&sim::ClosedLoopSettings::duration>("duration", Range::positive, 0, 0, "[s]"),
};

/// /simulation/integrator (CVODE).
inline const std::array kIntegrator{
    field<&sim::IntegratorSettings::method, &sim::kIntegratorMethodNames>(
        "method",
        "CVODE's method (Adams-Moulton with fixed-point iteration, or BDF with a dense Newton solve)"),
    field<&sim::IntegratorSettings::rtol>("rtol", Range::positive, 0, 0, "relative tolerance"),
    field<&sim::IntegratorSettings::atol>("atol", Range::positive, 0, 0, "absolute tolerance"),
    field<&sim::IntegratorSettings::max_steps>("max_steps", Range::integer, 1, 1000000000L,
                                               "CVODE steps allowed within one sample interval"),
};

/// /simulation/recovery (issue 4's criteria; window defaults to min(2 s, duration), the
/// thresholds by case: io/scenario_read_control.cpp's default_recovery).
inline const std::array kRecovery{
    field<&RecoveryCriteria::window>("window", Range::positive, 0, 0,
                                     "recovery is judged over the last `window` seconds")
        .defaults("min(2, duration)"),
    field<&RecoveryCriteria::max_horizontal_error>("max_horizontal_error", Range::positive, 0, 0, "[m]"),
    field<&RecoveryCriteria::max_vertical_error>("max_vertical_error", Range::positive, 0, 0, "[m]")
        .defaults("0.3; 1 for cases 3, 5; 3 for cases 4, 6, 7"),
    field<&RecoveryCriteria::max_tilt_deg>("max_tilt_deg", Range::positive, 0, 0,
                                           "body z axis from vertical [deg]")
        .defaults("15; 30 for cases 3-7"),
    field<&RecoveryCriteria::max_mean_drift>("max_mean_drift", Range::positive, 0, 0,
                                             "mean speed over the window [m/s]"),
    field<&RecoveryCriteria::thrust_bound_tolerance>(
        "thrust_bound_tolerance", Range::non_negative, 0, 0,
        "commanded thrusts within bounds to this after `t_settle` [N]"),
    field<&RecoveryCriteria::t_settle>("t_settle", Range::non_negative, 0, 0, "[s]"),
};

/// /simulation/failure_response (Sec. 5.2).
inline const std::array kFailureResponse{
    field<&FailureResponseCriteria::loss_window>(
        "loss_window", Range::positive, 0, 0,
        "with a failure in flight: the summary's `events.after_failure` covers [failure time, + this] [s]"),
    field<&FailureResponseCriteria::loss_altitude_drop>(
        "loss_altitude_drop", Range::positive, 0, 0,
        "control is lost when the altitude drops by more than this within the loss window [m] ..."),
    field<&FailureResponseCriteria::loss_tilt_deg>(
        "loss_tilt_deg", Range::positive, 0, 0,
        "... or the tilt exceeds this [deg]; the summary says which came "
        "first and when"),
    field<&FailureResponseCriteria::hold_window>(
        "hold_window", Range::positive, 0, 0,
        "`events.hold` covers [switch time (or failure time), + this] [s], cut at the end of the run"),
    field<&FailureResponseCriteria::hold_max_vertical_error>(
        "hold_max_vertical_error", Range::positive, 0, 0,
        "[m] from the reference; with a failure in flight, `recovered` also needs the hold checks"),
    field<&FailureResponseCriteria::hold_max_horizontal_error>("hold_max_horizontal_error", Range::positive,
                                                               0, 0, "[m] from the reference"),
};

/// /sensors/position, /sensors/attitude, /sensors/body_rates (Sec. 5.1).
inline const std::array kSensorChannel{
    field<&sim::SensorChannel::rate>("rate", Range::non_negative, 0, 0,
                                     "samples per second (0: every control sample)"),
    field<&sim::SensorChannel::noise_std>("noise_std", Range::non_negative, 0, 0,
                                          "standard deviation of the white noise on each component"),
};

/// /sensors/attitude and /sensors/body_rates, beside saturation (absent: no limit).
inline const std::array kSensorBias{
    field<&sim::SensorChannel::bias>(
        "bias", Range::any, 0, 0,
        "a constant bias added to each component (roll, pitch, yaw [rad]; body rates [rad/s])"),
};

/// /sensors/velocity.
inline const std::array kSensorVelocity{
    field<&sim::SensorSettings::velocity, &sim::kVelocitySourceNames>(
        "source",
        "`position_difference`: (p_k - p_k-1) / (t_k - t_k-1) of the two latest position samples (the "
        "paper's); "
        "the first reading is the true initial velocity"),
    field<&sim::SensorSettings::velocity_noise_std>(
        "noise_std", Range::non_negative, 0, 0,
        "[m/s], `true_state` only (a difference carries the position "
        "noise)"),
};

/// /sensors (Sec. 5.1), beside the channels.
inline const std::array kSensors{
    field<&sim::SensorSettings::delay>(
        "delay", Range::non_negative, 0, 0,
        "every reading is this old when the controller gets it [s]; before the first "
        "delayed sample the reading is the initial state"),
    field<&sim::SensorSettings::seed>(
        "seed", Range::integer, 0, 9007199254740991L,
        "of the noise (xoshiro256** and Box-Muller, defined in the code: the same seed "
        "gives the same noise on every platform)"),
};

/// /cost and /nominal_controller/cost: the weights of (21) and the references, beside
/// yaw_rate_reference. The defaults depend on the failure case (Tables 1-3); they are filled in
/// before the list is read. terminal_state_weights defaults to the stage weights: it is read
/// after them (kTerminalCost).
inline const std::array kCost{
    field<&CostSection::state_weights>(
        "state_weights", Range::non_negative, 0, 0,
        "s1..s13 of (21): position, velocity, body rates, quaternion error q_e0..q_e3")
        .defaults("Table 2"),
    field<&CostSection::input_weights>("input_weights", Range::non_negative, 0, 0, "r_i of (21)")
        .defaults("Table 3"),
    field<&CostSection::dummy_weights>("dummy_weights", Range::non_negative, 0, 0,
                                       "r'_i of the linear dummy penalty; > 0 for every working rotor with "
                                       "`bounds: dummy` (see below)")
        .defaults("Table 3"),
    field<&CostSection::state_reference>("state_reference", Range::any, 0, 0,
                                         "x_ref1..9: position, velocity, body rates"),
    field<&CostSection::quaternion_reference>("quaternion_reference", Range::any, 0, 0, "q_ref of (A.7)")
        .accepts("4 numbers, unit norm"),
    field<&CostSection::input_reference>("input_reference", Range::any, 0, 0, "u_ref [N]")
        .defaults("Table 1"),
};
inline const std::array kTerminalCost{
    field<&CostSection::terminal_state_weights>("terminal_state_weights", Range::non_negative, 0, 0,
                                                "terminal weights of (21)")
        .defaults("the stage weights"),
};

/// /plant, beside its airframe fields (kAirframe, inertia; default: /airframe), the rotor lag
/// fields and disturbance (sim/plant.hpp).
inline const std::array kPlant{
    field<&sim::PlantSettings::mass_scale>(
        "mass_scale", Range::positive, 0, 0,
        "the true mass is mass_scale * `/plant/mass` (for sweeps: mass +-10% is mass_scale in [0.9, 1.1])"),
    field<&sim::PlantSettings::inertia_scale>("inertia_scale", Range::positive, 0, 0,
                                              "the true inertia is inertia_scale * `/plant/inertia`"),
    field<&sim::PlantSettings::efficiency>(
        "efficiency", Range::any, 0, 0,
        "thrust per commanded thrust of rotors 1..6 (a partly failed rotor, e.g. "
        "0.7); applied after the actuators' clipping")
        .accepts("6 numbers in (0, 1]"),
    field<&sim::PlantSettings::quaternion_projection>(
        "quaternion_projection", Range::any, 0, 0,
        "renormalise the plant's quaternion at every sample boundary (and restart CVODE from there). CVODE's "
        "own "
        "`CVodeSetProjFn` serves BDF only, and the default method is Adams. The summary's "
        "`plant.max_quaternion_norm_error` reports the largest | |q| - 1 | at a sample boundary: the drift "
        "accumulated over the run without projection (about 7e-7 over 20 s of recommended case 1), one "
        "sample's drift with it (about 6e-11)"),
};
inline const std::array kRotorDynamics{
    field<&sim::RotorDynamics::time_constant>("rotor_time_constant", Range::non_negative, 0, 0,
                                              "tau [s] of a first-order thrust lag per rotor, tau T_dot = "
                                              "T_set - T, six more states of the plant's ODE "
                                              "(CVODE). 0: the thrust follows the command at once. The "
                                              "rotors start spun up to their first command; a "
                                              "stopped rotor spins down through the lag. With a lag the "
                                              "trace's u1..u6 are the rotors' thrusts at t_k "
                                              "(the command stays in u*_cmd)"),
    field<&sim::RotorDynamics::rate_limit>("thrust_rate_limit", Range::non_negative, 0, 0,
                                           "largest |T_dot| of a rotor [N/s] (0: none); needs "
                                           "`rotor_time_constant` > 0"),
};

/// /plant/disturbance.
inline const std::array kDisturbance{
    field<&sim::DisturbanceSettings::force>("force", Range::any, 0, 0,
                                            "constant force, world frame [N] (a steady wind)"),
    field<&sim::DisturbanceSettings::torque>("torque", Range::any, 0, 0, "constant torque, body frame [N m]"),
    field<&sim::DisturbanceSettings::force_noise_std>("force_noise_std", Range::non_negative, 0, 0,
                                                      "[N] per component"),
    field<&sim::DisturbanceSettings::torque_noise_std>("torque_noise_std", Range::non_negative, 0, 0,
                                                       "[N m] per component"),
    field<&sim::DisturbanceSettings::correlation_time>(
        "correlation_time", Range::non_negative, 0, 0,
        "0: white noise, a new draw every sample; > 0: a first-order Gauss-Markov gust with this correlation "
        "time "
        "[s] and the same standard deviation, d_k+1 = a d_k + sqrt(1 - a^2) sigma n_k, a = exp(-dt / T_c)"),
    field<&sim::DisturbanceSettings::seed>(
        "seed", Range::integer, 0, 9007199254740991L,
        "of the noise (the sensors' generator, the same on every platform, on a "
        "stream of its own: equal seeds do not give the sensors' noise)"),
};

/// /output.
/// /detector (issue 27), beside its type.
inline const std::array kWrenchDetector{
    field<&sim::WrenchDetectorSettings::threshold>("threshold", Range::positive, 0, 0,
                                                   "the statistic g above which it raises an alarm"),
    field<&sim::WrenchDetectorSettings::persistence>(
        "persistence", Range::non_negative, 0, 0, "g above the threshold this long before it isolates [s]"),
    field<&sim::WrenchDetectorSettings::observer_gain>("observer_gain", Range::positive, 0, 0,
                                                       "K [1/s] of the residuals: the momentum observer of "
                                                       "(6) for the torque, a first-order filter of m a_z - "
                                                       "sum(u) for the thrust"),
    field<&sim::WrenchDetectorSettings::thrust_scale>("thrust_scale", Range::positive, 0, 0,
                                                      "the thrust residual that counts 1 in g [N]"),
    field<&sim::WrenchDetectorSettings::torque_scale>("torque_scale", Range::positive, 0, 0,
                                                      "the torque residual that counts 1 in g [N m]"),
    field<&sim::WrenchDetectorSettings::rotor_time_constant>(
        "rotor_time_constant", Range::non_negative, 0, 0,
        "the detector's own model of a rotor lag [s] (0: none); the true vehicle's /plant is hidden from it"),
    field<&sim::WrenchDetectorSettings::stop_below>("stop_below", Range::non_negative, 0, 0,
                                                    "an isolated efficiency below this counts as a stop"),
    field<&sim::WrenchDetectorSettings::misfit_floor>(
        "misfit_floor", Range::non_negative, 0, 0,
        "isolation takes the fewest rotors whose best set leaves at most this misfit (in units of the "
        "statistic; "
        "of the order of a healthy flight's statistic)"),
    field<&sim::WrenchDetectorSettings::hypothesis_margin>(
        "hypothesis_margin", Range::positive, 0, 0,
        "when no set fits within the floor, a set of more rotors is isolated only when its misfit is this "
        "many "
        "times smaller than the best set of fewer (>= 1)"),
    field<&sim::WrenchDetectorSettings::ambiguity_gap>(
        "ambiguity_gap", Range::non_negative, 0, 0,
        "two sets of as many rotors whose misfits differ by less than this are ambiguous (an opposite pair "
        "gives no wrench at equal thrusts): the isolation waits for them to separate (0: never waits)"),
    field<&sim::WrenchDetectorSettings::ambiguity_wait>(
        "ambiguity_wait", Range::non_negative, 0, 0,
        "the longest an ambiguous isolation waits [s]; then the better fit is taken"),
};

/// /detector of type "esc", beside the keys it shares with the wrench detector (threshold,
/// persistence, rotor_time_constant, stop_below).
inline const std::array kEscDetector{
    field<&sim::EscDetectorSettings::filter_gain>(
        "filter_gain", Range::positive, 0, 0,
        "esc only: K [1/s] of the first-order filter of each rotor's predicted and measured speeds"),
    field<&sim::EscDetectorSettings::speed_scale>("speed_scale", Range::positive, 0, 0,
                                                  "esc only: the speed residual that counts 1 in g [rad/s]"),
    field<&sim::EscDetectorSettings::thrust_coefficient>(
        "thrust_coefficient", Range::positive, 0, 0,
        "esc only: the detector's own k_T [N/(rad/s)^2] (T = k_T omega^2) that turns a command into a "
        "speed; default the AscTec Firefly's, 8.54858e-06 (RotorS firefly.xacro)"),
    field<&sim::EscDetectorSettings::lag_uncertainty>(
        "lag_uncertainty", Range::non_negative, 0, 0,
        "esc only, with rotor_time_constant > 0: the true lag is taken to lie within rotor_time_constant x "
        "(1 +- this), in [0, 1); a speed between the three lags' predictions leaves no residual"),
};
/// The keys the ESC detector shares with the wrench detector, with the same meaning and defaults
/// (configs/README.md documents them once, as the wrench detector's).
inline const std::array kEscDetectorShared{
    field<&sim::EscDetectorSettings::threshold>("threshold", Range::positive, 0, 0, ""),
    field<&sim::EscDetectorSettings::persistence>("persistence", Range::non_negative, 0, 0, ""),
    field<&sim::EscDetectorSettings::rotor_time_constant>("rotor_time_constant", Range::non_negative, 0, 0,
                                                          ""),
    field<&sim::EscDetectorSettings::stop_below>("stop_below", Range::non_negative, 0, 0, ""),
};

/// /sensors/esc, beside its rate and noise_std.
inline const std::array kEscTelemetry{
    field<&sim::SensorSettings::esc_thrust_coefficient>(
        "thrust_coefficient", Range::positive, 0, 0,
        "the true rotors' k_T [N/(rad/s)^2]: a rotor of thrust T reads sqrt(T / k_T); default the AscTec "
        "Firefly's, 8.54858e-06 (RotorS firefly.xacro; 838 rad/s gives 6.0 N, the paper's u_max)"),
};

inline const std::array kOutput{
    field<&OutputSection::trace>("trace", Range::any, 0, 0, "write `trace.csv`"),
    field<&OutputSection::trace_every>("trace_every", Range::integer, 1, 1000000000L,
                                       "write every k-th sample (the final sample is always written)"),
};

}  // namespace hexmpc::io::fields
