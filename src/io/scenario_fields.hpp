#pragma once
// The field lists of the scenario's flat sections (io/field_list.hpp): the reader and the
// resolved writer of io/scenario.cpp both go through them. Sections with structure of their own
// (/failure, /initial_state, /cost, /sensors' velocity, the airframe's inertia, the closed sets
// named by NameTables) are read and written by hand beside them.
#include "io/field_list.hpp"
#include "io/scenario.hpp"

namespace hexmpc::io::fields {

using model::AirframeParameters;

/// /airframe (Table 4); the combination is checked by model::Airframe.
inline const FieldList<AirframeParameters, 7> kAirframe{{
    field<&AirframeParameters::mass>("mass", Range::any, 0, 0, "m [kg]"),
    field<&AirframeParameters::gravity>("gravity", Range::any, 0, 0, "g [m/s^2]"),
    field<&AirframeParameters::arm_length>("arm_length", Range::any, 0, 0, "l [m]"),
    field<&AirframeParameters::rotor_coefficient>("rotor_coefficient", Range::any, 0, 0, "k [m], reaction torque per thrust (Eq. 3)"),
    field<&AirframeParameters::drag_coefficient>("drag_coefficient", Range::any, 0, 0, "gamma [N m s/rad]"),
    field<&AirframeParameters::u_min>("u_min", Range::any, 0, 0, "thrust lower bound [N] (18)"),
    field<&AirframeParameters::u_max>("u_max", Range::any, 0, 0, "thrust upper bound [N] (18)"),
}};

/// /controller with type cgmres: the solver's settings (Table 5), beside model, bounds,
/// fb_smoothing and preconditioner.
inline const FieldList<solver::SolverSettings, 17> kSolver{{
    field<&solver::SolverSettings::N>("N", Range::integer, 1, 100000, "grid points on the horizon"),
    field<&solver::SolverSettings::Tf>("T_f", Range::positive, 0, 0, "final horizon length of (16) [s]"),
    field<&solver::SolverSettings::alpha>("alpha", Range::positive, 0, 0, "horizon growth rate of (16) [1/s]"),
    field<&solver::SolverSettings::zeta>("zeta", Range::positive, 0, 0, "stabilisation of the continuation (14) [1/s]"),
    field<&solver::SolverSettings::kmax>("kmax", Range::integer, 1, 1000000, "GMRES iterations per update"),
    field<&solver::SolverSettings::fd_step>("fd_step", Range::positive, 0, 0, "forward-difference step of the products"),
    field<&solver::SolverSettings::newton_tolerance>("newton_tolerance", Range::positive, 0, 0, "||(17)|| of the start-up"),
    field<&solver::SolverSettings::newton_max_iterations>("newton_max_iterations", Range::integer, 1, 100000, "start-up iterations"),
    field<&solver::SolverSettings::residual_limit>("residual_limit", Range::positive, 0, 0, "||F|| above this ends the run as diverged"),
    field<&solver::SolverSettings::correction_kmax>("correction_kmax", Range::integer, 1, 1000000, "GMRES iterations per Newton-GMRES correction"),
    field<&solver::SolverSettings::solve_tolerance>("solve_tolerance", Range::positive, 0, 0, "method converged: ||F|| reached per sample"),
    field<&solver::SolverSettings::solve_max_iterations>("solve_max_iterations", Range::integer, 1, 100000, "method converged: Newton steps per sample"),
    field<&solver::SolverSettings::safeguard_threshold>("safeguard_threshold", Range::positive, 0, 0, "||F|| above which the safeguard corrects"),
    field<&solver::SolverSettings::safeguard_corrections>("safeguard_corrections", Range::integer, 0, 100000, "Newton-GMRES corrections per update when it fires (0: off)"),
    field<&solver::SolverSettings::step_limit>("step_limit", Range::non_negative, 0, 0, "largest |dt U_dot| entry per update (0: off)"),
    field<&solver::SolverSettings::restart_threshold>("restart_threshold", Range::non_negative, 0, 0, "||F|| above which U restarts from (17) (0: off)"),
    field<&solver::SolverSettings::prediction_diagnostics>("prediction_diagnostics", Range::any, 0, 0, "trace T(t) and the predicted |q| range"),
}};

/// /controller with type cgmres: the bound policies' settings (ocp::BoundSettings), beside bounds.
inline const FieldList<ocp::BoundSettings, 1> kBoundSettings{{
    field<&ocp::BoundSettings::fb_smoothing>("fb_smoothing", Range::positive, 0, 0,
                                             "eps of the smoothed Fischer-Burmeister function"),
}};

/// /controller with type cgmres: the prediction model's settings (model::ModelSettings).
inline const FieldList<model::ModelSettings, 1> kModelSettings{{
    field<&model::ModelSettings::quaternion_stabilisation>("quaternion_stabilisation", Range::non_negative, 0, 0,
                                                           "kappa of kappa (1 - |q|^2) q in (7) [1/s]"),
}};

/// /simulation/integrator (CVODE), beside method.
inline const FieldList<sim::IntegratorSettings, 3> kIntegrator{{
    field<&sim::IntegratorSettings::rtol>("rtol", Range::positive, 0, 0, "relative tolerance"),
    field<&sim::IntegratorSettings::atol>("atol", Range::positive, 0, 0, "absolute tolerance"),
    field<&sim::IntegratorSettings::max_steps>("max_steps", Range::integer, 1, 1000000000L, "steps per sample interval"),
}};

/// /simulation/recovery (issue 4's criteria; window defaults to min(2 s, duration)).
inline const FieldList<RecoveryCriteria, 7> kRecovery{{
    field<&RecoveryCriteria::window>("window", Range::positive, 0, 0, "judged over the last window [s]"),
    field<&RecoveryCriteria::max_horizontal_error>("max_horizontal_error", Range::positive, 0, 0, "[m]"),
    field<&RecoveryCriteria::max_vertical_error>("max_vertical_error", Range::positive, 0, 0, "[m]"),
    field<&RecoveryCriteria::max_tilt_deg>("max_tilt_deg", Range::positive, 0, 0, "body z from vertical [deg]"),
    field<&RecoveryCriteria::max_mean_drift>("max_mean_drift", Range::positive, 0, 0, "mean speed over the window [m/s]"),
    field<&RecoveryCriteria::thrust_bound_tolerance>("thrust_bound_tolerance", Range::non_negative, 0, 0, "[N] after t_settle"),
    field<&RecoveryCriteria::t_settle>("t_settle", Range::non_negative, 0, 0, "[s]"),
}};

/// /simulation/failure_response (Sec. 5.2).
inline const FieldList<FailureResponseCriteria, 6> kFailureResponse{{
    field<&FailureResponseCriteria::loss_window>("loss_window", Range::positive, 0, 0, "[s] after the failure"),
    field<&FailureResponseCriteria::loss_altitude_drop>("loss_altitude_drop", Range::positive, 0, 0, "[m]"),
    field<&FailureResponseCriteria::loss_tilt_deg>("loss_tilt_deg", Range::positive, 0, 0, "[deg]"),
    field<&FailureResponseCriteria::hold_window>("hold_window", Range::positive, 0, 0, "[s] from the switch"),
    field<&FailureResponseCriteria::hold_max_vertical_error>("hold_max_vertical_error", Range::positive, 0, 0, "[m]"),
    field<&FailureResponseCriteria::hold_max_horizontal_error>("hold_max_horizontal_error", Range::positive, 0, 0, "[m]"),
}};

/// /sensors/position, /sensors/attitude, /sensors/body_rates (Sec. 5.1).
inline const FieldList<sim::SensorChannel, 2> kSensorChannel{{
    field<&sim::SensorChannel::rate>("rate", Range::non_negative, 0, 0, "samples per second (0: every control sample)"),
    field<&sim::SensorChannel::noise_std>("noise_std", Range::non_negative, 0, 0, "white noise per component"),
}};

/// /cost and /nominal_controller/cost: the weights of (21) and the references, beside
/// yaw_rate_reference. The defaults depend on the failure case (Tables 1-3); they are filled in
/// before the list is read. terminal_state_weights defaults to the stage weights: it is read
/// after them (kTerminalCost).
inline const FieldList<CostSection, 6> kCost{{
    field<&CostSection::state_weights>("state_weights", Range::non_negative, 0, 0, "s1..s13 of (21), Table 2"),
    field<&CostSection::input_weights>("input_weights", Range::non_negative, 0, 0, "r_i of (21), Table 3"),
    field<&CostSection::dummy_weights>("dummy_weights", Range::non_negative, 0, 0, "r'_i of the dummy penalty, Table 3"),
    field<&CostSection::state_reference>("state_reference", Range::any, 0, 0, "x_ref of position, velocity, body rates"),
    field<&CostSection::quaternion_reference>("quaternion_reference", Range::any, 0, 0, "q_ref, a unit quaternion"),
    field<&CostSection::input_reference>("input_reference", Range::any, 0, 0, "u_ref, Table 1 [N]"),
}};
inline const FieldList<CostSection, 1> kTerminalCost{{
    field<&CostSection::terminal_state_weights>("terminal_state_weights", Range::non_negative, 0, 0,
                                                "terminal weights of (21); default: the stage weights"),
}};

/// /sensors (Sec. 5.1), beside the channels and velocity.
inline const FieldList<sim::SensorSettings, 2> kSensors{{
    field<&sim::SensorSettings::delay>("delay", Range::non_negative, 0, 0, "measurement delay [s]"),
    field<&sim::SensorSettings::seed>("seed", Range::integer, 0, 9007199254740991L, "noise seed (at most 2^53 - 1)"),
}};

/// /plant, beside its airframe fields (kAirframe, inertia; default: /airframe), the rotor lag
/// fields and disturbance (sim/plant.hpp).
inline const FieldList<sim::PlantSettings, 4> kPlant{{
    field<&sim::PlantSettings::mass_scale>("mass_scale", Range::positive, 0, 0, "true mass = mass_scale * mass"),
    field<&sim::PlantSettings::inertia_scale>("inertia_scale", Range::positive, 0, 0, "true inertia = inertia_scale * inertia"),
    field<&sim::PlantSettings::efficiency>("efficiency", Range::any, 0, 0, "thrust per commanded thrust of rotors 1..6, in (0, 1]"),
    field<&sim::PlantSettings::quaternion_projection>("quaternion_projection", Range::any, 0, 0,
                                                      "renormalise the plant's q at every sample boundary"),
}};
inline const FieldList<sim::RotorDynamics, 2> kRotorDynamics{{
    field<&sim::RotorDynamics::time_constant>("rotor_time_constant", Range::non_negative, 0, 0,
                                              "first-order thrust lag tau [s] (0: none)"),
    field<&sim::RotorDynamics::rate_limit>("thrust_rate_limit", Range::non_negative, 0, 0,
                                           "largest |dT/dt| of a rotor [N/s] (0: none; needs tau > 0)"),
}};

/// /plant/disturbance.
inline const FieldList<sim::DisturbanceSettings, 6> kDisturbance{{
    field<&sim::DisturbanceSettings::force>("force", Range::any, 0, 0, "constant force, world frame [N] (wind)"),
    field<&sim::DisturbanceSettings::torque>("torque", Range::any, 0, 0, "constant torque, body frame [N m]"),
    field<&sim::DisturbanceSettings::force_noise_std>("force_noise_std", Range::non_negative, 0, 0, "[N] per component"),
    field<&sim::DisturbanceSettings::torque_noise_std>("torque_noise_std", Range::non_negative, 0, 0, "[N m] per component"),
    field<&sim::DisturbanceSettings::correlation_time>("correlation_time", Range::non_negative, 0, 0,
                                                       "gust correlation time [s] (0: white, held per sample)"),
    field<&sim::DisturbanceSettings::seed>("seed", Range::integer, 0, 9007199254740991L, "noise seed (at most 2^53 - 1)"),
}};

/// /sensors/attitude and /sensors/body_rates, beside saturation (absent: no limit).
inline const FieldList<sim::SensorChannel, 1> kSensorBias{{
    field<&sim::SensorChannel::bias>("bias", Range::any, 0, 0, "constant bias per component (roll, pitch, yaw [rad]; rates [rad/s])"),
}};

/// /output.
inline const FieldList<OutputSection, 2> kOutput{{
    field<&OutputSection::trace>("trace", Range::any, 0, 0, "write trace.csv"),
    field<&OutputSection::trace_every>("trace_every", Range::integer, 1, 1000000000L, "write every k-th sample"),
}};

}  // namespace hexmpc::io::fields
