#include "solver/solver_status.hpp"

namespace hexmpc::solver {

const char* to_string(UpdateStatus status) {
  switch (status) {
    case UpdateStatus::ok: return "ok";
    case UpdateStatus::non_finite: return "non_finite";
    case UpdateStatus::residual_limit: return "residual_limit";
    case UpdateStatus::model_singular: return "model_singular";
  }
  return "unknown";
}

const char* to_string(NonFiniteSource source) {
  switch (source) {
    case NonFiniteSource::none: return "none";
    case NonFiniteSource::measured_state: return "measured_state";
    case NonFiniteSource::decision: return "decision";
    case NonFiniteSource::state_prediction: return "state_prediction";
    case NonFiniteSource::costate: return "costate";
    case NonFiniteSource::optimality_residual: return "optimality_residual";
    case NonFiniteSource::update_direction: return "update_direction";
  }
  return "unknown";
}

}  // namespace hexmpc::solver
