#include <decobench/deco/planner.h>
#include <decobench/task/task_spec.h>

namespace decobench::deco {

const char* PlanStatusName(PlanStatus status) {
  switch (status) {
    case PlanStatus::kOk: return "ok";
    case PlanStatus::kAlreadySatisfied: return "already_satisfied";
    case PlanStatus::kUnparsable: return "unparsable";
    case PlanStatus::kUnknownObject: return "unknown_object";
    case PlanStatus::kNoPlan: return "no_plan";
    case PlanStatus::kRefused: return "refused";
    case PlanStatus::kMalformedOutput: return "malformed_output";
    case PlanStatus::kUnknownSkill: return "unknown_skill";
    case PlanStatus::kTimeout: return "timeout";
    case PlanStatus::kTransportError: return "transport_error";
    case PlanStatus::kUnknownWord: return "unknown_word";
    case PlanStatus::kInvalidInput: return "invalid_input";
  }
  return "unknown";
}

}  // namespace decobench::deco
